// Writes the reducer's fixture campaign file (campaign_fixture.hpp) through the real store,
// for the `dustdem reduce` and plot_campaign.py end-to-end tests.
//
// usage: reduce_make_campaign FILE.h5 [--partial | --bad-spectrum]
//   FILE must not exist; exit 0 on success, 2 on bad usage, 1 if writing fails.

#include <mpi.h>

#include <cstdio>
#include <exception>
#include <optional>
#include <string_view>

#include "tests/reduce/campaign_fixture.hpp"

int main(int argc, char** argv) {
    MPI_Init(&argc, &argv);
    using dem::test::FixtureKind;
    std::optional<FixtureKind> kind;
    if (argc == 2) {
        kind = FixtureKind::Complete;
    } else if (argc == 3 && std::string_view(argv[2]) == "--partial") {
        kind = FixtureKind::Partial;
    } else if (argc == 3 && std::string_view(argv[2]) == "--bad-spectrum") {
        kind = FixtureKind::BadSpectrum;
    }
    int status = 0;
    if (!kind) {
        std::fprintf(stderr, "usage: %s FILE.h5 [--partial | --bad-spectrum]\n", argv[0]);
        status = 2;
    } else {
        try {
            dem::test::write_fixture(argv[1], MPI_COMM_WORLD, *kind);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "%s: %s\n", argv[0], e.what());
            status = 1;
        }
    }
    MPI_Finalize();
    return status;
}
