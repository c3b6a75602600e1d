// CellGrid against a brute-force O(N²) reference (Cabana-style), for several thread counts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "engine/core/errors.hpp"
#include "engine/neighbor/cell_grid.hpp"

namespace dem {
namespace {

constexpr double r1 = 1e-7;        ///< monomer radius [m]
constexpr double default_cutoff = 2.3e-7;  ///< neighbour cutoff, 2r1 + skin [m]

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

/// A cloud and the ids it is stored with: a fixed pseudo-random permutation, so storage order
/// and id order differ.
struct Cloud {
    std::vector<Vec3> x;
    std::vector<ParticleId> id;
    std::vector<std::uint32_t> index_of_id;
};

Cloud with_shuffled_ids(std::vector<Vec3> x, std::uint64_t seed) {
    Cloud c;
    c.x = std::move(x);
    c.id.resize(c.x.size());
    std::iota(c.id.begin(), c.id.end(), ParticleId{0});
    std::mt19937_64 rng(seed);
    std::shuffle(c.id.begin(), c.id.end(), rng);
    c.index_of_id.resize(c.x.size());
    for (std::size_t k = 0; k < c.x.size(); ++k) {
        c.index_of_id[c.id[k]] = static_cast<std::uint32_t>(k);
    }
    return c;
}

void expect_same(const std::vector<Candidate>& found, const std::vector<Candidate>& expected,
                 const std::string& context) {
    ASSERT_EQ(found.size(), expected.size()) << context;
    for (std::size_t k = 0; k < found.size(); ++k) {
        ASSERT_EQ(found[k].key, expected[k].key)
            << context << ", pair " << k << ": expected (" << expected[k].key.lo << ", "
            << expected[k].key.hi << "), found (" << found[k].key.lo << ", " << found[k].key.hi
            << ")";
        ASSERT_EQ(found[k].lo_index, expected[k].lo_index) << context << ", pair " << k;
        ASSERT_EQ(found[k].hi_index, expected[k].hi_index) << context << ", pair " << k;
    }
}

/// Checks find_pairs against the brute force with 1, 2 and 3 threads (each a fresh grid);
/// returns the number of pairs.
std::size_t expect_brute_force_pairs(const Cloud& c, double cut = default_cutoff) {
    const auto expected = brute_force(c.x, c.id, c.index_of_id, cut);
    for (const int threads : {1, 2, 3}) {
        CellGrid grid;
        std::vector<Candidate> found;
        grid.find_pairs(c.x, c.id, c.index_of_id, cut, threads, found);
        expect_same(found, expected, std::to_string(threads) + " threads");
    }
    return expected.size();
}

double uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

/// A point uniform in the unit cube [1].
Vec3 unit_cube(std::mt19937_64& rng) {
    const double x = uniform(rng);
    const double y = uniform(rng);
    return Vec3(x, y, uniform(rng));
}

/// Edge of the cube that n monomers fill to the filling factor φ [m].
double cube_edge(std::size_t n, double phi) {
    return std::cbrt(static_cast<double>(n) * 4.0 / 3.0 * std::numbers::pi * r1 * r1 * r1 / phi);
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

TEST(CellGrid, MatchesBruteForceOnUniformPorousCloud) {
    // Filling factor ~0.13 like a BPCA aggregate: 2000 monomers in a cube of edge
    // (2000 · 4/3 π r1³ / 0.13)^(1/3) ≈ 4 µm.
    std::mt19937_64 rng(11);
    const double edge = cube_edge(2000, 0.13);  // [m]
    std::vector<Vec3> x(2000);
    for (Vec3& p : x) p = unit_cube(rng) * edge;
    EXPECT_GT(expect_brute_force_pairs(with_shuffled_ids(std::move(x), 1)), 1000u);
}

TEST(CellGrid, MatchesBruteForceOnClusteredCloud) {
    // Tight clumps (many particles per cell), some touching, plus a thin background. The
    // clumps spread over 50 µm, so the keys need 23 bits: three radix passes.
    std::mt19937_64 rng(12);
    std::vector<Vec3> x;
    for (int clump = 0; clump < 12; ++clump) {
        const double spread = clump < 8 ? 3e-6 : 5e-5;  // [m]
        const Vec3 centre = unit_cube(rng) * spread;
        for (int k = 0; k < 60; ++k) x.push_back(centre + unit_cube(rng) * 4e-7);
    }
    for (int k = 0; k < 300; ++k) x.push_back(unit_cube(rng) * 4e-6);
    EXPECT_GT(expect_brute_force_pairs(with_shuffled_ids(std::move(x), 2)), 5000u);
}

TEST(CellGrid, MatchesBruteForceOnSparseCloudSpanningManyCells) {
    // Small fragments up to 0.2 m apart, close to the 2^20-cell limit (0.24 m) along x and
    // far apart along y and z too: the cell keys need 58 bits (six radix passes, near the
    // longest case), and most neighbour columns are empty.
    std::mt19937_64 rng(13);
    std::vector<Vec3> x;
    const Vec3 corners[] = {{0, 0, 0}, {0.2, 0, 0}, {0, 0.15, 0}, {0, 0, 0.1}, {0.2, 0.15, 0.1},
                            {0.1, 0.07, 0.05}, {0.1 + 3e-7, 0.07, 0.05}};
    for (const Vec3& corner : corners) {
        for (int k = 0; k < 80; ++k) x.push_back(corner + unit_cube(rng) * 1e-6);
    }
    EXPECT_GT(expect_brute_force_pairs(with_shuffled_ids(std::move(x), 3)), 100u);
}

TEST(CellGrid, MatchesBruteForceWithParticlesExactlyOnCellBoundaries) {
    // A lattice of spacing cutoff / 2 from the box corner puts every particle on cell faces,
    // edges or corners; lattice neighbours two steps apart sit at distances rounding to
    // about the cutoff, on either side of it.
    std::vector<Vec3> x;
    for (int i = 0; i < 8; ++i) {
        for (int j = 0; j < 8; ++j) {
            for (int k = 0; k < 8; ++k) x.push_back(Vec3(i, j, k) * (0.5 * default_cutoff));
        }
    }
    EXPECT_GT(expect_brute_force_pairs(with_shuffled_ids(std::move(x), 4)), 2000u);
}

TEST(CellGrid, FindsPairJustInsideCutoffThatRoundingPutsTwoCellsApart) {
    // Found by search: with a cell edge of exactly the cutoff, (x − lo) / cutoff is 15.99…
    // for the second particle and 17.0… for the third although they are 0.99999999999999967
    // cutoff apart, so a 27-cell search skips the pair. The cell edge's margin covers this.
    const double cut = 0x1.edebd6525c993p-23;  // 2.3e-7 m
    std::vector<Vec3> x = {Vec3(0, 0, 0), Vec3(0x1.edebd6525c993p-19, 0, 0),
                           Vec3(0x1.066549dbc1316p-18, 0, 0)};
    ASSERT_LT((x[1] - x[2]).squaredNorm(), cut * cut);
    EXPECT_EQ(expect_brute_force_pairs(with_shuffled_ids(std::move(x), 5), cut), 1u);
}

TEST(CellGrid, MatchesBruteForceOnCloudAtNegativeCoordinates) {
    std::mt19937_64 rng(14);
    std::vector<Vec3> x(1500);
    for (Vec3& p : x) p = Vec3(-3e-3, -1e-6, -7e-2) + unit_cube(rng) * 3e-6;
    EXPECT_GT(expect_brute_force_pairs(with_shuffled_ids(std::move(x), 6)), 1000u);
}

TEST(CellGrid, FindsAllPairsWhenEveryParticleIsInOneCell) {
    // Every pair is within the cutoff; each lo's run is long (up to n − 1 entries).
    std::mt19937_64 rng(15);
    std::vector<Vec3> x(150);
    for (Vec3& p : x) p = unit_cube(rng) * (0.5 * default_cutoff);
    EXPECT_EQ(expect_brute_force_pairs(with_shuffled_ids(std::move(x), 7)), 150u * 149u / 2u);
}

TEST(CellGrid, HandlesNoOneAndTwoParticles) {
    const auto pairs = [](std::vector<Vec3> x) {
        return expect_brute_force_pairs(with_shuffled_ids(std::move(x), 8));
    };
    EXPECT_EQ(pairs({}), 0u);
    EXPECT_EQ(pairs({Vec3(1, 2, 3)}), 0u);
    EXPECT_EQ(pairs({Vec3(0, 0, 0), Vec3(0, 0, 2e-7)}), 1u);
    EXPECT_EQ(pairs({Vec3(0, 0, 0), Vec3(0, 0, 3e-7)}), 0u);
    EXPECT_EQ(pairs({Vec3(1, 1, 1), Vec3(1, 1, 1)}), 1u);
}

TEST(CellGrid, GivesBitwiseIdenticalOutputForAnyThreadCount) {
    // Large enough that every thread gets many cells; compared with the brute force too.
    std::mt19937_64 rng(16);
    std::vector<Vec3> x(6000);
    const double edge = cube_edge(6000, 0.13);  // [m]
    for (Vec3& p : x) p = unit_cube(rng) * edge;
    const Cloud c = with_shuffled_ids(std::move(x), 9);
    const auto expected = brute_force(c.x, c.id, c.index_of_id, default_cutoff);
    for (const int threads : {1, 2, 3, 4, 7}) {
        CellGrid grid;
        std::vector<Candidate> found;
        grid.find_pairs(c.x, c.id, c.index_of_id, default_cutoff, threads, found);
        expect_same(found, expected, std::to_string(threads) + " threads");
    }
}

TEST(CellGrid, ReusesOneGridAcrossCallsWithDifferentParticleCounts) {
    // Rebuilds in a simulation call the same grid over and over; stale scratch from a larger
    // or smaller earlier call must not leak into the result.
    std::mt19937_64 rng(17);
    CellGrid grid;
    std::vector<Candidate> found = {Candidate{PairKey{7, 9}, 1, 2}};  // cleared by find_pairs
    int call = 0;
    for (const std::size_t n : {800u, 50u, 0u, 2500u, 1u, 300u, 2500u, 2u}) {
        const double edge = 1e-7 * std::cbrt(static_cast<double>(n) * 30.0) + 1e-9;  // [m]
        std::vector<Vec3> x(n);
        const Vec3 offset = Vec3(1e-5, 1e-5, -1e-5).cwiseProduct(unit_cube(rng));  // [m]
        for (Vec3& p : x) p = offset + unit_cube(rng) * edge;
        const Cloud c = with_shuffled_ids(std::move(x), 10 + n);
        const int threads = 1 + call % 3;
        grid.find_pairs(c.x, c.id, c.index_of_id, default_cutoff, threads, found);
        expect_same(found, brute_force(c.x, c.id, c.index_of_id, default_cutoff),
                    "call " + std::to_string(call) + ", n = " + std::to_string(n) + ", " +
                        std::to_string(threads) + " threads");
        ++call;
    }
}

TEST(CellGrid, RejectsCloudSpanningMoreThan2To20Cells) {
    // 2^20 cells of 2.3e-7 m are 0.241 m.
    const Cloud c = with_shuffled_ids({Vec3(0, 0, 0), Vec3(0, 0.25, 0)}, 11);
    CellGrid grid;
    std::vector<Candidate> found;
    EXPECT_THROW(grid.find_pairs(c.x, c.id, c.index_of_id, default_cutoff, 1, found),
                 SimulationError);
}

TEST(CellGrid, RejectsIdNotBelowParticleCount) {
    const std::vector<Vec3> x = {Vec3(0, 0, 0), Vec3(1e-7, 0, 0)};
    const std::vector<ParticleId> id = {0, 2};
    const std::vector<std::uint32_t> index_of_id = {0, 1, 1};
    CellGrid grid;
    std::vector<Candidate> found;
    EXPECT_THROW(grid.find_pairs(x, id, index_of_id, default_cutoff, 1, found), SimulationError);
}

}  // namespace
}  // namespace dem
