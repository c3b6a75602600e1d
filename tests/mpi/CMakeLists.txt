# MPI tier (style.md §12): googletest executables with their own main (tests/support/mpi_gtest_main.cpp:
# MPI_Init/MPI_Finalize, quiet ranks ≠ 0, MPI_Abort on any failure), run under mpiexec by
# dustdem_add_mpi_test (cmake/dustdem_tests.cmake).

# Parallel HDF5: the raw collective-create / independent-write pattern (2 ranks), and the
# CampaignStore tests by concern, as io/store_*.cpp split it (test_store_create: create and
# open refusals, a create that runs out of space; test_store_rows: row round trips, a row
# write that runs out of space on one rank; test_store_reduced: /reduced), each one
# executable run at 1, 2 and 3 ranks.
dustdem_add_mpi_test(mpi_parallel_hdf5_raw RANKS 2 LABEL mpi
    SOURCES test_parallel_hdf5.cpp ${PROJECT_SOURCE_DIR}/tests/support/mpi_gtest_main.cpp
    LIBS dustdem::io)
foreach(concern create rows reduced)
    dustdem_test_executable(mpi_store_${concern}_exe
        SOURCES test_store_${concern}.cpp ${PROJECT_SOURCE_DIR}/tests/support/mpi_gtest_main.cpp
        LIBS dustdem::io MPI::MPI_CXX)
    foreach(ranks 1 2 3)
        dustdem_add_mpi_test(mpi_store_${concern}_np${ranks} RANKS ${ranks} LABEL mpi
            EXECUTABLE mpi_store_${concern}_exe)
    endforeach()
endforeach()

# `dustdem campaign` end to end (tests/mpi/campaign_cli_test.sh): a plain driver that starts
# `mpiexec -n K dustdem campaign ...` itself and checks the files with serial h5py
# (check_campaign_file.py). smoke_np2 runs jobs/smoke.json on 2 ranks and leaves the
# uninterrupted reference run that the 1-rank, more-workers-than-tasks, kill/resume and
# signal tests compare with, bitwise, as do heartbeat (--progress-s lines on 1 and 2 ranks)
# and serial_stop (a stop signal during a 1-rank task: acknowledged, the task given up, exit 3,
# resumed); dry_run checks `--dry-run` (nothing written, each model timed) on a new and on the
# finished reference campaign.
set(DUSTDEM_CAMPAIGN_TEST_WORK ${CMAKE_CURRENT_BINARY_DIR}/campaign_runs)
function(dustdem_add_campaign_cli_test scenario ranks)
    add_test(NAME mpi_campaign_${scenario}
        COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/campaign_cli_test.sh ${scenario}
                $<TARGET_FILE:dustdem> ${MPIEXEC_EXECUTABLE} ${PROJECT_SOURCE_DIR}
                ${DUSTDEM_CAMPAIGN_TEST_WORK})
    set_tests_properties(mpi_campaign_${scenario} PROPERTIES LABELS mpi TIMEOUT 120
        ENVIRONMENT "${DUSTDEM_MPI_ENV}" PROCESSORS ${ranks} ${ARGN})
endfunction()
dustdem_add_campaign_cli_test(smoke_np2 2 FIXTURES_SETUP campaign_smoke_reference)
foreach(scenario np1 more_workers kill_resume signal_stop heartbeat from_files mass_ratio dry_run)
    dustdem_add_campaign_cli_test(${scenario} 2 FIXTURES_REQUIRED campaign_smoke_reference)
endforeach()
dustdem_add_campaign_cli_test(serial_stop 1 FIXTURES_REQUIRED campaign_smoke_reference)
dustdem_add_campaign_cli_test(failing_task 2)
dustdem_add_campaign_cli_test(bad_input 2 FIXTURES_REQUIRED campaign_smoke_reference)

# `dustdem compare` on store-written campaigns with known differences (one rank: creating a
# store needs MPI; the comparison is serial). It also runs the dustdem executable.
dustdem_add_mpi_test(mpi_compare RANKS 1 LABEL mpi TIMEOUT 120
    SOURCES test_compare.cpp ${PROJECT_SOURCE_DIR}/tests/support/mpi_gtest_main.cpp
    LIBS dustdem::campaign)
target_compile_definitions(mpi_compare_exe PRIVATE DUSTDEM_EXE="$<TARGET_FILE:dustdem>")
add_dependencies(mpi_compare_exe dustdem)
