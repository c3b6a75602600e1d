#include "analysis/realizations.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace {

using V = std::vector<double>;

// Means and standard errors of three O(1) numbers: a few ulps.
constexpr double tol = 1e-14;
// v_fra goes through log10 and pow: a few ulps, relative.
constexpr double rel_tol = 1e-13;
const double nan = std::numeric_limits<double>::quiet_NaN();

TEST(Realizations, MeanAndStandardErrorOfThreeValues) {
    // {1, 2, 4}: mean 7/3; Σ(x − mean)² = (16 + 1 + 25)/9 = 14/3; s² = 7/3; stderr = sqrt(7)/3
    const auto s = dem::analysis::sample_statistics(V{1.0, 2.0, 4.0});
    EXPECT_NEAR(s.mean, 7.0 / 3.0, tol);
    EXPECT_NEAR(s.standard_error, std::sqrt(7.0) / 3.0, tol);
    EXPECT_EQ(s.n_used, 3u);
    EXPECT_EQ(s.n_excluded, 0u);
}

TEST(Realizations, SingleRealizationHasZeroStandardError) {
    const auto s = dem::analysis::sample_statistics(V{0.42});
    EXPECT_EQ(s.mean, 0.42);
    EXPECT_EQ(s.standard_error, 0.0);
}

TEST(Realizations, NaNValueMakesMeanAndStandardErrorNaN) {
    for (const V& values : {V{1.0, nan, 3.0}, V{nan}}) {
        const auto s = dem::analysis::sample_statistics(values);
        EXPECT_TRUE(std::isnan(s.mean));
        EXPECT_TRUE(std::isnan(s.standard_error));
    }
}

TEST(Realizations, CurveStatisticsPointByPointOverThreeRealizations) {
    // point 0: {0.5, 0.7, 0.6} and point 1: {0.1, −0.1, 0}: means 0.6 and 0; deviations ±0.1
    // and 0 in both, so s² = 0.02/2 = 0.01 and stderr = 0.1/sqrt(3)
    const auto c = dem::analysis::curve_statistics({V{0.5, 0.1}, V{0.7, -0.1}, V{0.6, 0.0}});
    ASSERT_EQ(c.mean.size(), 2u);
    ASSERT_EQ(c.standard_error.size(), 2u);
    EXPECT_NEAR(c.mean[0], 0.6, tol);
    EXPECT_NEAR(c.mean[1], 0.0, tol);
    EXPECT_NEAR(c.standard_error[0], 0.1 / std::sqrt(3.0), tol);
    EXPECT_NEAR(c.standard_error[1], 0.1 / std::sqrt(3.0), tol);
}

TEST(Realizations, CurveStatisticsMissingPointIsNaNOnlyThere) {
    const auto c = dem::analysis::curve_statistics({V{0.5, 0.1}, V{0.7, nan}});
    EXPECT_NEAR(c.mean[0], 0.6, tol);
    EXPECT_TRUE(std::isnan(c.mean[1]));
    EXPECT_TRUE(std::isnan(c.standard_error[1]));
}

TEST(Realizations, CurveStatisticsRejectsNoCurvesOrUnequalLengths) {
    EXPECT_THROW(dem::analysis::curve_statistics({}), std::invalid_argument);
    EXPECT_THROW(dem::analysis::curve_statistics({V{1.0, 2.0}, V{1.0}}), std::invalid_argument);
    EXPECT_THROW(dem::analysis::sample_statistics(V{}), std::invalid_argument);
}

TEST(Realizations, FragmentationVelocityPerRealizationAndItsStatistics) {
    // on v = {1, 10⁴} m/s the fractions 0.25, 0.5, 0.75 give v_fra = 10, 100, 1000 m/s;
    // mean 370; deviations −360, −270, 630: Σ² = 599400, s² = 299700, stderr = sqrt(99900)
    const V v{1.0, 1.0e4};
    const auto s = dem::analysis::fragmentation_velocity_statistics(
        v, {V{0.25, -0.75}, V{0.5, -0.5}, V{0.75, -0.25}});
    ASSERT_EQ(s.per_realization.size(), 3u);
    EXPECT_NEAR(s.per_realization[0], 10.0, rel_tol * 10.0);
    EXPECT_NEAR(s.per_realization[1], 100.0, rel_tol * 100.0);
    EXPECT_NEAR(s.per_realization[2], 1000.0, rel_tol * 1000.0);
    EXPECT_NEAR(s.statistics.mean, 370.0, rel_tol * 370.0);
    EXPECT_NEAR(s.statistics.standard_error, std::sqrt(99900.0), rel_tol * 316.0);
    EXPECT_EQ(s.statistics.n_used, 3u);
    EXPECT_EQ(s.statistics.n_excluded, 0u);
}

TEST(Realizations, RealizationWithoutCrossingIsExcludedAndCounted) {
    // v_fra = {10, none, 1000}: mean of the two is 505, stderr = |1000 − 10|/2 = 495
    const auto s = dem::analysis::fragmentation_velocity_statistics(
        V{1.0, 1.0e4}, {V{0.25, -0.75}, V{0.5, 0.4}, V{0.75, -0.25}});
    EXPECT_TRUE(std::isnan(s.per_realization[1]));
    EXPECT_NEAR(s.statistics.mean, 505.0, rel_tol * 505.0);
    EXPECT_NEAR(s.statistics.standard_error, 495.0, rel_tol * 495.0);
    EXPECT_EQ(s.statistics.n_used, 2u);
    EXPECT_EQ(s.statistics.n_excluded, 1u);
}

TEST(Realizations, NoRealizationWithCrossingGivesNaNStatistics) {
    const auto s = dem::analysis::sample_statistics_excluding_nan(V{nan, nan});
    EXPECT_TRUE(std::isnan(s.mean));
    EXPECT_TRUE(std::isnan(s.standard_error));
    EXPECT_EQ(s.n_used, 0u);
    EXPECT_EQ(s.n_excluded, 2u);
}

TEST(Realizations, SingleRealizationVelocityHasZeroStandardError) {
    const auto s =
        dem::analysis::fragmentation_velocity_statistics(V{10.0, 100.0}, {V{0.5, -0.5}});
    EXPECT_NEAR(s.statistics.mean, std::sqrt(1000.0), rel_tol * 31.6);
    EXPECT_EQ(s.statistics.standard_error, 0.0);
}

}  // namespace
