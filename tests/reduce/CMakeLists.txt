# The reducer (campaign/reduce.hpp) and `dustdem reduce` end to end, on a campaign file
# with hand-chosen results written through the real CampaignStore (campaign_fixture.hpp).
# Creating that file is collective (MPI_Init), so these executables init MPI themselves and
# run as one-rank MPI singletons, without mpiexec. ${DUSTDEM_MPI_ENV} is set in case the
# MPI library wants it (root in containers).

add_library(dustdem_reduce_fixture STATIC campaign_fixture.cpp)
target_link_libraries(dustdem_reduce_fixture PUBLIC dustdem::campaign)
target_include_directories(dustdem_reduce_fixture PUBLIC ${PROJECT_SOURCE_DIR})
dustdem_target_options(dustdem_reduce_fixture)

# Unit: every /reduced value against hand-computed ones; partial campaigns; reruns; text.
dustdem_test_executable(reduce_test_reducer SOURCES test_reducer.cpp
    ${PROJECT_SOURCE_DIR}/tests/support/mpi_gtest_main.cpp
    LIBS dustdem_reduce_fixture GTest::gmock)
add_test(NAME reduce_reducer COMMAND reduce_test_reducer)
set_tests_properties(reduce_reducer PROPERTIES LABELS unit TIMEOUT 60
    ENVIRONMENT "${DUSTDEM_MPI_ENV}")

# The fixture file on disk, for the two end-to-end tests.
add_executable(reduce_make_campaign make_campaign.cpp)
target_link_libraries(reduce_make_campaign PRIVATE dustdem_reduce_fixture)
dustdem_target_options(reduce_make_campaign)

# `dustdem reduce` on the fixture: exit codes, stdout table, --csv, --json, rerun.
add_test(NAME reduce_cli
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/reduce_cli_test.sh
            $<TARGET_FILE:reduce_make_campaign> $<TARGET_FILE:dustdem>
            ${CMAKE_CURRENT_BINARY_DIR}/cli)
set_tests_properties(reduce_cli PROPERTIES LABELS unit TIMEOUT 60
    ENVIRONMENT "${DUSTDEM_MPI_ENV}")

# analysis/plot_campaign.py on a reduced fixture: every figure file exists and is non-empty.
# Exit 77 (SKIPPED, with the reason printed) when /usr/bin/python3 lacks matplotlib or h5py.
add_test(NAME reduce_plot_campaign
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/plot_campaign_test.sh
            $<TARGET_FILE:reduce_make_campaign> $<TARGET_FILE:dustdem>
            ${PROJECT_SOURCE_DIR}/analysis/plot_campaign.py ${CMAKE_CURRENT_BINARY_DIR}/plot)
set_tests_properties(reduce_plot_campaign PROPERTIES LABELS regression TIMEOUT 120
    SKIP_RETURN_CODE 77 ENVIRONMENT "${DUSTDEM_MPI_ENV}")

# analysis/plot_compare.py on two reduced fixtures, and its refusals (exit 2). Exit 77
# (SKIPPED, with the reason printed) when /usr/bin/python3 lacks matplotlib or h5py.
add_test(NAME reduce_plot_compare
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/plot_compare_test.sh
            $<TARGET_FILE:reduce_make_campaign> $<TARGET_FILE:dustdem>
            ${PROJECT_SOURCE_DIR}/analysis/plot_compare.py ${CMAKE_CURRENT_BINARY_DIR}/plot_compare)
set_tests_properties(reduce_plot_compare PROPERTIES LABELS regression TIMEOUT 120
    SKIP_RETURN_CODE 77 ENVIRONMENT "${DUSTDEM_MPI_ENV}")
