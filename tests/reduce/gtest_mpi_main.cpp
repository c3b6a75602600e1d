// googletest main for the reducer tests: they build campaign files with CampaignStore::create,
// which is collective and needs MPI_Init; they run on one rank, started directly (an MPI
// singleton), not under mpiexec.

#include <mpi.h>

#include <gtest/gtest.h>

int main(int argc, char** argv) {
    MPI_Init(&argc, &argv);
    testing::InitGoogleTest(&argc, argv);
    const int status = RUN_ALL_TESTS();
    MPI_Finalize();
    return status;
}
