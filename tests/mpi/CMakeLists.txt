# MPI tier (style.md §12): googletest executables with their own main (mpi_gtest_main.cpp:
# MPI_Init/MPI_Finalize, quiet ranks ≠ 0, MPI_Abort on any failure), run under mpiexec by
# dustdem_add_mpi_test (cmake/dustdem_tests.cmake).

# Parallel HDF5: the raw collective-create / independent-write pattern (2 ranks) and the
# CampaignStore round trips at 1, 2 and 3 ranks; one executable, filtered per test.
dustdem_add_mpi_test(mpi_parallel_hdf5_raw RANKS 2 LABEL mpi
    SOURCES test_parallel_hdf5.cpp mpi_gtest_main.cpp
    LIBS dustdem::campaign
    ARGS --gtest_filter=ParallelHdf5.*)
foreach(ranks 1 2 3)
    dustdem_add_mpi_test(mpi_campaign_store_np${ranks} RANKS ${ranks} LABEL mpi
        EXECUTABLE mpi_parallel_hdf5_raw_exe
        ARGS --gtest_filter=CampaignStore.*)
endforeach()
