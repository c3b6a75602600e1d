# Scripts in jobs/ that are not campaigns: their arguments and behaviour.
add_test(NAME jobs_bench_vs_lammps
    COMMAND /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_vs_lammps_test.sh
            ${PROJECT_SOURCE_DIR}/jobs/bench-vs-lammps.sh $<TARGET_FILE:dustdem>)
set_tests_properties(jobs_bench_vs_lammps PROPERTIES LABELS unit TIMEOUT 120)
