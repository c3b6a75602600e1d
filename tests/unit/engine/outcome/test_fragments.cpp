// Unit tests of engine/outcome/fragments: components, labels, N_lar, spectrum and f_gro on
// hand-built graphs.

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "engine/core/errors.hpp"
#include "engine/core/random.hpp"
#include "engine/outcome/fragments.hpp"

namespace dem {
namespace {

using Pair = std::pair<std::uint32_t, std::uint32_t>;
using Spectrum = std::vector<std::pair<std::size_t, std::size_t>>;

std::size_t particles_in(const Spectrum& s) {
    std::size_t n = 0;
    for (auto [size, count] : s) n += size * count;
    return n;
}

TEST(Fragments, SeparateClusters) {
    // {0,1,2} {3} {4,5} {6}
    const std::vector<Pair> pairs = {{0, 1}, {2, 1}, {5, 4}};
    const Fragments f = find_fragments(7, pairs);
    EXPECT_EQ(f.label, (std::vector<std::uint32_t>{0, 0, 0, 1, 2, 2, 3}));
    EXPECT_EQ(f.size, (std::vector<std::size_t>{3, 1, 2, 1}));
    EXPECT_EQ(f.largest, 3u);
    EXPECT_EQ(f.spectrum, (Spectrum{{1, 2}, {2, 1}, {3, 1}}));
}

TEST(Fragments, SingleParticle) {
    const Fragments f = find_fragments(1, {});
    EXPECT_EQ(f.label, (std::vector<std::uint32_t>{0}));
    EXPECT_EQ(f.largest, 1u);
    EXPECT_EQ(f.spectrum, (Spectrum{{1, 1}}));
}

TEST(Fragments, EmptyGraphHasNoFragments) {
    const Fragments f = find_fragments(0, {});
    EXPECT_TRUE(f.label.empty());
    EXPECT_EQ(f.largest, 0u);
    EXPECT_TRUE(f.spectrum.empty());
}

TEST(Fragments, NoContactsGiveMonomers) {
    const Fragments f = find_fragments(5, {});
    EXPECT_EQ(f.largest, 1u);
    EXPECT_EQ(f.spectrum, (Spectrum{{1, 5}}));
    EXPECT_EQ(f.label, (std::vector<std::uint32_t>{0, 1, 2, 3, 4}));
}

TEST(Fragments, AllMergedWithDuplicatesAndSelfPairs) {
    const std::vector<Pair> pairs = {{3, 0}, {0, 3}, {1, 1}, {1, 2}, {2, 3}, {4, 0}, {2, 1}};
    const Fragments f = find_fragments(5, pairs);
    EXPECT_EQ(f.largest, 5u);
    EXPECT_EQ(f.spectrum, (Spectrum{{5, 1}}));
    EXPECT_EQ(f.label, std::vector<std::uint32_t>(5, 0));
}

TEST(Fragments, ShuffledChainIsOneComponent) {
    constexpr std::uint32_t n = 1000;
    std::vector<Pair> chain;
    for (std::uint32_t i = 0; i + 1 < n; ++i) chain.emplace_back(i + 1, i);
    RandomStream random(3, 0);
    for (std::size_t i = chain.size() - 1; i > 0; --i) {  // Fisher–Yates with our stream
        std::swap(chain[i], chain[random.next_u64() % (i + 1)]);
    }
    const Fragments f = find_fragments(n, chain);
    EXPECT_EQ(f.largest, n);
    EXPECT_EQ(f.spectrum, (Spectrum{{n, 1}}));
    // cutting one link in the middle leaves two pieces of 400 and 600
    std::vector<Pair> cut;
    for (const Pair& p : chain) {
        if (std::min(p.first, p.second) != 399) cut.push_back(p);
    }
    const Fragments g = find_fragments(n, cut);
    EXPECT_EQ(g.largest, 600u);
    EXPECT_EQ(g.spectrum, (Spectrum{{400, 1}, {600, 1}}));
    EXPECT_EQ(g.label[399], 0u);
    EXPECT_EQ(g.label[400], 1u);
}

TEST(Fragments, OutputDoesNotDependOnPairOrder) {
    constexpr std::uint32_t n = 300;
    RandomStream random(8, 0);
    std::vector<Pair> pairs;
    for (int k = 0; k < 250; ++k) {
        pairs.emplace_back(static_cast<std::uint32_t>(random.next_u64() % n),
                           static_cast<std::uint32_t>(random.next_u64() % n));
    }
    const Fragments a = find_fragments(n, pairs);
    std::reverse(pairs.begin(), pairs.end());
    for (Pair& p : pairs) std::swap(p.first, p.second);
    const Fragments b = find_fragments(n, pairs);
    EXPECT_EQ(a.label, b.label);
    EXPECT_EQ(a.size, b.size);
    EXPECT_EQ(a.spectrum, b.spectrum);
    EXPECT_EQ(particles_in(a.spectrum), n);
    EXPECT_EQ(std::accumulate(a.size.begin(), a.size.end(), std::size_t{0}), n);
    EXPECT_EQ(a.largest, *std::max_element(a.size.begin(), a.size.end()));
    // every pair joins particles with the same label
    for (auto [i, j] : pairs)
        EXPECT_EQ(a.label[i], a.label[j]) << "pair (" << i << ", " << j << ")";
}

TEST(Fragments, OutOfRangePairThrows) {
    const std::vector<Pair> pairs = {{0, 5}};
    EXPECT_THROW(find_fragments(5, pairs), SimulationError);
}

TEST(GrowthEfficiency, HandComputedValues) {
    EXPECT_DOUBLE_EQ(growth_efficiency(200, 100, 100), 1.0);  // perfect merger
    EXPECT_DOUBLE_EQ(growth_efficiency(100, 100, 100), 0.0);  // bouncing, no transfer
    EXPECT_DOUBLE_EQ(growth_efficiency(50, 100, 100), -0.5);  // erosion
    EXPECT_DOUBLE_EQ(growth_efficiency(130, 100, 60), 0.5);   // unequal sizes
    EXPECT_DOUBLE_EQ(growth_efficiency(0, 100, 100), -1.0);
}

TEST(GrowthEfficiency, FromFragmentsOfAMergedPair) {
    // target {0..3}, projectile {4..6}; one contact joins them except particle 6
    const std::vector<Pair> pairs = {{0, 1}, {1, 2}, {2, 3}, {4, 5}, {3, 4}};
    const Fragments f = find_fragments(7, pairs);
    EXPECT_DOUBLE_EQ(growth_efficiency(f.largest, 4, 3), 2.0 / 3.0);
}

TEST(GrowthEfficiency, RejectsImpossibleCounts) {
    EXPECT_THROW(growth_efficiency(10, 10, 0), SimulationError);
    EXPECT_THROW(growth_efficiency(21, 10, 10), SimulationError);
}

}  // namespace
}  // namespace dem
