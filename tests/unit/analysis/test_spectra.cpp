#include "analysis/spectra.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using dem::analysis::TaskGrid;
using I = std::vector<std::int64_t>;
using U8 = std::vector<std::uint8_t>;

// Weighted sums of integers ≤ 4 with weights 1/4 and 1/2: exact in binary, so ulps suffice.
constexpr double tol = 1e-14;

TEST(Spectra, CumulativeCountsFromFragmentList) {
    // N_tot = 20: five monomers, two trimers, one 9-mer; unsorted and zero-padded like a row
    // of /results/fragments
    const I pairs{3, 2, 1, 5, 9, 1, 0, 0, 0, 0};
    const auto n_cum = dem::analysis::cumulative_counts(pairs, I{0, 1, 2, 3, 8, 9, 20});
    const std::vector<double> expected{0, 5, 5, 11, 11, 20, 20};
    ASSERT_EQ(n_cum.size(), expected.size());
    for (std::size_t k = 0; k < expected.size(); ++k) EXPECT_EQ(n_cum[k], expected[k]) << k;
}

TEST(Spectra, CumulativeCountAtTotalSizeIsTotalParticleNumber) {
    const I pairs{1, 2, 2, 1, 6, 1};  // 2 + 2 + 6 = 10
    EXPECT_EQ(dem::analysis::cumulative_counts(pairs, I{10}).front(), 10.0);
}

TEST(Spectra, CumulativeCountsRejectsBadInput) {
    EXPECT_THROW(dem::analysis::cumulative_counts(I{1, 2, 3}, I{1}), std::invalid_argument);
    EXPECT_THROW(dem::analysis::cumulative_counts(I{2, -1}, I{1}), std::invalid_argument);
    EXPECT_THROW(dem::analysis::cumulative_counts(I{0, 3}, I{1}), std::invalid_argument);
    EXPECT_THROW(dem::analysis::cumulative_counts(I{1, 1}, I{2, 2}), std::invalid_argument);
    EXPECT_THROW(dem::analysis::cumulative_counts(I{1, 1}, I{3, 1}), std::invalid_argument);
}

TEST(Spectra, CommonSizesAreDistinctSizesOfDoneTasksPlusTotal) {
    // 3 tasks of 2 pairs each, N_tot = 10; task 1 is not done and its sizes are ignored
    const I fragments{1, 4, 6, 1,   // task 0: 4 monomers + one 6-mer
                      3, 1, 7, 1,   // task 1 (not done)
                      2, 2, 6, 1};  // task 2: two dimers + one 6-mer
    const auto sizes = dem::analysis::common_sizes(fragments, 2, U8{1, 0, 1}, 10);
    EXPECT_EQ(sizes, (I{1, 2, 6, 10}));
}

TEST(Spectra, CommonSizesRejectsFragmentLargerThanTotal) {
    EXPECT_THROW(dem::analysis::common_sizes(I{11, 1}, 1, U8{1}, 10), std::invalid_argument);
    EXPECT_THROW(dem::analysis::common_sizes(I{1, 1, 0}, 1, U8{1}, 10), std::invalid_argument);
}

TEST(Spectra, TableAveragesOverB2SizeBySize) {
    // one model, one velocity, B² = {0, 1/2, 1} (weights 1/4, 1/2, 1/4), N_tot = 4:
    //   b0: one 4-mer         N_cum(≤1, ≤2, ≤4) = {0, 0, 4}
    //   b1: two monomers + dimer                = {2, 4, 4}
    //   b2: four monomers                       = {4, 4, 4}
    // ⟨N_cum⟩ = {0 + 1 + 1, 0 + 2 + 1, 4} = {2, 3, 4}
    const I fragments{4, 1, 0, 0, 1, 2, 2, 1, 1, 4, 0, 0};
    const auto t = dem::analysis::cumulative_count_table(fragments, 2, U8{1, 1, 1},
                                                         TaskGrid{1, 1, 1, 3}, 4, I{1, 2, 4},
                                                         std::vector<double>{0.0, 0.5, 1.0});
    ASSERT_EQ(t.size(), 1u);
    ASSERT_EQ(t[0].size(), 1u);
    ASSERT_EQ(t[0][0].size(), 3u);
    EXPECT_NEAR(t[0][0][0], 2.0, tol);
    EXPECT_NEAR(t[0][0][1], 3.0, tol);
    EXPECT_NEAR(t[0][0][2], 4.0, tol);
}

TEST(Spectra, TaskNotDoneMakesItsColumnNaNAtEverySize) {
    // one model, two velocities, B² = {0, 1}, N_tot = 2; task 3 (v = 1, b = 1) is not done,
    // and its zero padding must not be read as an empty spectrum
    const I fragments{2, 1, 1, 2, 1, 2, 0, 0};
    const auto t = dem::analysis::cumulative_count_table(fragments, 1, U8{1, 1, 1, 0},
                                                         TaskGrid{1, 1, 2, 2}, 2, I{1, 2},
                                                         std::vector<double>{0.0, 1.0});
    EXPECT_NEAR(t[0][0][0], 1.0, tol);  // (0 + 2)/2
    EXPECT_NEAR(t[0][0][1], 2.0, tol);
    EXPECT_TRUE(std::isnan(t[0][1][0]));
    EXPECT_TRUE(std::isnan(t[0][1][1]));
}

TEST(Spectra, TableRejectsDoneTaskNotHoldingTotalParticleNumber) {
    try {
        dem::analysis::cumulative_count_table(I{2, 1, 1, 1}, 1, U8{1, 1}, TaskGrid{1, 1, 1, 2},
                                              2, I{1, 2}, std::vector<double>{0.0, 1.0});
        ADD_FAILURE() << "no std::invalid_argument thrown";
    } catch (const std::invalid_argument& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("task 1 hold 1 particles"), std::string::npos) << msg;
    }
}

}  // namespace
