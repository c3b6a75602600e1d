// CellGrid against a brute-force O(N²) reference (Cabana-style), for several thread counts.
#include <gtest/gtest.h>

#include <random>

#include "engine/neighbor/cell_grid.hpp"

namespace dem {
namespace {

std::vector<Candidate> brute_force(const std::vector<Vec3>& x, const std::vector<ParticleId>& id,
                                   const std::vector<std::uint32_t>& index_of_id, double cutoff) {
    std::vector<Candidate> out;
    for (ParticleId a = 0; a < x.size(); ++a) {
        for (ParticleId b = a + 1; b < x.size(); ++b) {
            const auto ia = index_of_id[a], ib = index_of_id[b];
            if ((x[ia] - x[ib]).squaredNorm() < cutoff * cutoff) out.push_back({PairKey{a, b}, ia, ib});
        }
    }
    (void)id;
    return out;
}

TEST(CellGrid, FindsExactlyThePairsWithinCutoffSortedByKey) {
    std::mt19937_64 rng(3);
    auto u = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
    const std::size_t n = 700;
    std::vector<Vec3> x(n);
    std::vector<ParticleId> id(n);
    std::vector<std::uint32_t> index_of_id(n);
    for (std::size_t k = 0; k < n; ++k) {
        // A dense blob plus a few far outliers, so cells are sparse and the box is large.
        x[k] = k % 50 == 0 ? Vec3(1e-3 * u(), -2e-3 * u(), 5e-4 * u())
                           : Vec3(2e-6 * u(), 2e-6 * u(), 2e-6 * u());
        id[k] = static_cast<ParticleId>((k * 389) % n);  // a permutation: storage ≠ id order
        index_of_id[id[k]] = static_cast<std::uint32_t>(k);
    }
    const double cutoff = 2.3e-7;
    const auto expected = brute_force(x, id, index_of_id, cutoff);
    ASSERT_GT(expected.size(), 500u) << "the test must contain many pairs";
    for (const int threads : {1, 2, 3}) {
        CellGrid grid;
        std::vector<Candidate> found;
        grid.find_pairs(x, id, index_of_id, cutoff, threads, found);
        ASSERT_EQ(found.size(), expected.size()) << threads << " threads";
        for (std::size_t k = 0; k < found.size(); ++k) {
            ASSERT_EQ(found[k].key, expected[k].key) << "pair " << k << ", " << threads << " threads";
            ASSERT_EQ(found[k].lo_index, expected[k].lo_index);
            ASSERT_EQ(found[k].hi_index, expected[k].hi_index);
        }
    }
}

}  // namespace
}  // namespace dem
