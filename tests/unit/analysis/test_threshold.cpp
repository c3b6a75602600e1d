#include "analysis/threshold.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using dem::analysis::fragmentation_velocity;
using V = std::vector<double>;

// v_fra = 10^(log10 v_i + ...) goes through log10 and pow: a few ulps, relative.
constexpr double rel_tol = 1e-13;
const double nan = std::numeric_limits<double>::quiet_NaN();

TEST(Threshold, InterpolatesLinearlyInLogVelocityAtTheCrossing) {
    // f_i/(f_i − f_j) = 0.5 between 10 and 100 m/s: the geometric mean sqrt(1000)
    EXPECT_NEAR(fragmentation_velocity(V{10.0, 100.0}, V{0.5, -0.5}), std::sqrt(1000.0),
                rel_tol * 31.6);
    // fraction 0.75 between 1 and 10⁴ m/s: 10^(4·0.75) = 1000
    EXPECT_NEAR(fragmentation_velocity(V{1.0, 1.0e4}, V{0.75, -0.25}), 1000.0, rel_tol * 1000.0);
}

TEST(Threshold, RecoversZeroOfCurveLinearInLogVelocityOnNonUniformGrid) {
    // f = 1.2 − 0.6 log10 v is zero at v = 100 m/s; log-linear interpolation is exact for it
    const V v{10.0, 17.0, 40.0, 95.0, 180.0, 400.0};
    V f;
    for (double vi : v) f.push_back(1.2 - 0.6 * std::log10(vi));
    EXPECT_NEAR(fragmentation_velocity(v, f), 100.0, rel_tol * 100.0);
}

TEST(Threshold, InterpolatesBetweenTheBracketingPointsOfAnUnevenGrid) {
    // crossing between 20 and 80 m/s with fraction 0.2/(0.2 + 0.2) = 0.5: sqrt(20·80) = 40
    EXPECT_NEAR(fragmentation_velocity(V{10.0, 20.0, 80.0}, V{0.6, 0.2, -0.2}), 40.0,
                rel_tol * 40.0);
}

TEST(Threshold, NoSignChangeGivesNaN) {
    EXPECT_TRUE(std::isnan(fragmentation_velocity(V{10.0, 20.0, 40.0}, V{0.9, 0.5, 0.1})));
    EXPECT_TRUE(std::isnan(fragmentation_velocity(V{10.0, 20.0, 40.0}, V{-0.1, -0.5, -0.9})));
    EXPECT_TRUE(std::isnan(fragmentation_velocity(V{10.0}, V{0.5})));
    EXPECT_TRUE(std::isnan(fragmentation_velocity(V{}, V{})));
}

TEST(Threshold, MinusToPlusIsNotACrossing) {
    // − → + between 10 and 20 is skipped; the + → − between 20 and 40 has fraction 0.5
    EXPECT_NEAR(fragmentation_velocity(V{10.0, 20.0, 40.0}, V{-0.2, 0.4, -0.4}),
                std::sqrt(800.0), rel_tol * 28.3);
}

TEST(Threshold, CrossingExactlyOnGridPointReturnsThatGridVelocity) {
    EXPECT_EQ(fragmentation_velocity(V{10.0, 20.0, 40.0}, V{0.3, 0.0, -0.1}), 20.0);
}

TEST(Threshold, RunOfZerosBeforeNegativeReturnsTheFirstZero) {
    EXPECT_EQ(fragmentation_velocity(V{10.0, 20.0, 30.0, 40.0}, V{0.3, 0.0, 0.0, -0.1}), 20.0);
}

TEST(Threshold, TouchingZeroWithoutGoingNegativeIsNotACrossing) {
    // + 0 + − : the zero at 20 m/s is a touch; the crossing is between 30 and 40 (fraction 0.5)
    EXPECT_NEAR(fragmentation_velocity(V{10.0, 20.0, 30.0, 40.0}, V{0.3, 0.0, 0.2, -0.2}),
                std::sqrt(1200.0), rel_tol * 34.6);
    // + + 0 at the end of the grid: never seen negative, so no crossing
    EXPECT_TRUE(std::isnan(fragmentation_velocity(V{10.0, 20.0, 40.0}, V{0.3, 0.1, 0.0})));
}

TEST(Threshold, ZeroBeforeAnyPositiveValueIsNotACrossing) {
    // 0 − + − : the first + → − is between 30 and 40 m/s (fraction 0.5)
    EXPECT_NEAR(fragmentation_velocity(V{10.0, 20.0, 30.0, 40.0}, V{0.0, -0.1, 0.2, -0.2}),
                std::sqrt(1200.0), rel_tol * 34.6);
}

TEST(Threshold, FirstOfTwoCrossingsIsChosen) {
    const V v{10.0, 100.0, 1000.0, 10000.0};
    EXPECT_NEAR(fragmentation_velocity(v, V{0.5, -0.5, 0.5, -0.5}), std::sqrt(1000.0),
                rel_tol * 31.6);
}

TEST(Threshold, MissingValueBeforeTheCrossingGivesNaN) {
    // the NaN at 20 m/s could hide an earlier crossing
    EXPECT_TRUE(std::isnan(fragmentation_velocity(V{10.0, 20.0, 40.0, 80.0},
                                                  V{0.5, nan, 0.2, -0.2})));
}

TEST(Threshold, MissingValueAfterTheCrossingIsIgnored) {
    EXPECT_NEAR(fragmentation_velocity(V{10.0, 100.0, 1000.0}, V{0.5, -0.5, nan}),
                std::sqrt(1000.0), rel_tol * 31.6);
}

TEST(Threshold, RejectsVelocitiesNotStrictlyIncreasing) {
    try {
        fragmentation_velocity(V{10.0, 20.0, 20.0}, V{0.5, 0.1, -0.1});
        ADD_FAILURE() << "no std::invalid_argument thrown";
    } catch (const std::invalid_argument& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("v_col[2] = 20"), std::string::npos) << msg;
        EXPECT_NE(msg.find("strictly increasing"), std::string::npos) << msg;
    }
    EXPECT_THROW(fragmentation_velocity(V{20.0, 10.0}, V{0.5, -0.5}), std::invalid_argument);
}

TEST(Threshold, RejectsNonPositiveOrNonFiniteVelocities) {
    EXPECT_THROW(fragmentation_velocity(V{0.0, 10.0}, V{0.5, -0.5}), std::invalid_argument);
    EXPECT_THROW(fragmentation_velocity(V{-1.0, 10.0}, V{0.5, -0.5}), std::invalid_argument);
    EXPECT_THROW(fragmentation_velocity(V{nan, 10.0}, V{0.5, -0.5}), std::invalid_argument);
}

TEST(Threshold, RejectsMismatchedLengths) {
    EXPECT_THROW(fragmentation_velocity(V{10.0, 20.0}, V{0.5}), std::invalid_argument);
}

}  // namespace
