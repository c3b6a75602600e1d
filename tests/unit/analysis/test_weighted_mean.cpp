#include "analysis/weighted_mean.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using dem::analysis::B2Rule;

// Weights and means are sums of a few O(1) terms: a few ulps of 1.
constexpr double tol = 1e-15;

std::vector<double> thirteen_point_grid() {
    std::vector<double> b2(13);
    for (std::size_t k = 0; k <= 12; ++k) b2[k] = static_cast<double>(k) / 12.0;  // 12/12 == 1
    return b2;
}

/// The message of the std::invalid_argument that `f` throws, or "" (a failure) if none.
template <class F>
std::string invalid_argument_message(F f) {
    try {
        f();
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    ADD_FAILURE() << "no std::invalid_argument thrown";
    return "";
}

TEST(WeightedMean, TrapezoidWeightsOnThirteenPointGridAreOneTwentyFourthAtEndsAndOneTwelfthInside) {
    const auto w = dem::analysis::trapezoid_weights(thirteen_point_grid());
    ASSERT_EQ(w.size(), 13u);
    EXPECT_NEAR(w.front(), 1.0 / 24.0, tol);
    EXPECT_NEAR(w.back(), 1.0 / 24.0, tol);
    for (std::size_t k = 1; k < 12; ++k) EXPECT_NEAR(w[k], 1.0 / 12.0, tol) << "k = " << k;
}

TEST(WeightedMean, TrapezoidWeightsOnUnevenGridAreHalfTheNeighbouringIntervals) {
    // intervals 0.25 and 0.75: w = {0.25/2, (0.25 + 0.75)/2, 0.75/2}
    const auto w = dem::analysis::trapezoid_weights(std::vector<double>{0.0, 0.25, 1.0});
    ASSERT_EQ(w.size(), 3u);
    EXPECT_NEAR(w[0], 0.125, tol);
    EXPECT_NEAR(w[1], 0.5, tol);
    EXPECT_NEAR(w[2], 0.375, tol);
}

TEST(WeightedMean, TwoPointGridGivesHalfAndHalf) {
    const auto w = dem::analysis::trapezoid_weights(std::vector<double>{0.0, 1.0});
    ASSERT_EQ(w.size(), 2u);
    EXPECT_NEAR(w[0], 0.5, tol);
    EXPECT_NEAR(w[1], 0.5, tol);
}

TEST(WeightedMean, MeanOfLinearFunctionInB2EqualsItsMidpointValue) {
    // A = 3 + 2 B²: ⟨A⟩ = ∫₀¹ A d(B²) = A(B² = 1/2) = 4, exact for the trapezoid on any grid
    for (const auto& b2 : {thirteen_point_grid(), std::vector<double>{0.0, 0.1, 0.35, 0.9, 1.0}}) {
        std::vector<double> a;
        for (double x : b2) a.push_back(3.0 + 2.0 * x);
        EXPECT_NEAR(dem::analysis::trapezoid_mean(b2, a), 4.0, 4 * tol) << b2.size() << " points";
    }
}

TEST(WeightedMean, TrapezoidAndPlainMeanDifferForCurvedFunction) {
    // A = B⁴ = x² with x = B² = k/12. Trapezoid: 1/3 + h²/12·(A'(1) − A'(0)) = 1/3 + 2/(144·12)
    // = 289/864. Plain: (1/13) Σ k²/144 = 650/(13·144) = 25/72.
    const auto b2 = thirteen_point_grid();
    std::vector<double> a;
    for (double x : b2) a.push_back(x * x);
    EXPECT_NEAR(dem::analysis::trapezoid_mean(b2, a), 289.0 / 864.0, 4 * tol);
    EXPECT_NEAR(dem::analysis::plain_mean(a), 25.0 / 72.0, 4 * tol);
}

TEST(WeightedMean, PlainRuleWeightsAreOneOverN) {
    const auto w = dem::analysis::b2_weights(std::vector<double>{0.0, 0.25, 1.0}, B2Rule::Plain);
    ASSERT_EQ(w.size(), 3u);
    for (double wk : w) EXPECT_NEAR(wk, 1.0 / 3.0, tol);
    const auto trapezoid =
        dem::analysis::b2_weights(std::vector<double>{0.0, 0.25, 1.0}, B2Rule::Trapezoid);
    EXPECT_NEAR(trapezoid[0], 0.125, tol);
}

TEST(WeightedMean, WeightedMeanIsTheWeightedSum) {
    EXPECT_NEAR(dem::analysis::weighted_mean(std::vector<double>{0.25, 0.5, 0.25},
                                             std::vector<double>{4.0, 8.0, -4.0}),
                4.0, tol);
}

TEST(WeightedMean, MissingValuePropagatesAsNaN) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const std::vector<double> b2{0.0, 0.5, 1.0};
    EXPECT_TRUE(std::isnan(dem::analysis::trapezoid_mean(b2, std::vector<double>{1.0, nan, 1.0})));
    EXPECT_TRUE(std::isnan(dem::analysis::plain_mean(std::vector<double>{1.0, nan})));
}

TEST(WeightedMean, RejectsGridWithFewerThanTwoPoints) {
    const auto msg = invalid_argument_message(
        [] { dem::analysis::trapezoid_weights(std::vector<double>{0.0}); });
    EXPECT_NE(msg.find("at least 2"), std::string::npos) << msg;
    EXPECT_THROW(dem::analysis::validate_b2_grid(std::vector<double>{}), std::invalid_argument);
}

TEST(WeightedMean, RejectsGridNotStartingAtZero) {
    const auto msg = invalid_argument_message(
        [] { dem::analysis::validate_b2_grid(std::vector<double>{0.125, 0.5, 1.0}); });
    EXPECT_NE(msg.find("b_off2[0] = 0.125"), std::string::npos) << msg;
    EXPECT_NE(msg.find("first point is exactly 0"), std::string::npos) << msg;
}

TEST(WeightedMean, RejectsGridNotEndingAtOne) {
    const auto msg = invalid_argument_message(
        [] { dem::analysis::validate_b2_grid(std::vector<double>{0.0, 0.5, 0.875}); });
    EXPECT_NE(msg.find("b_off2[2] = 0.875"), std::string::npos) << msg;
    EXPECT_NE(msg.find("last point is exactly 1"), std::string::npos) << msg;
}

TEST(WeightedMean, RejectsGridNotStrictlyIncreasing) {
    const auto repeated = invalid_argument_message(
        [] { dem::analysis::validate_b2_grid(std::vector<double>{0.0, 0.5, 0.5, 1.0}); });
    EXPECT_NE(repeated.find("b_off2[2] = 0.5"), std::string::npos) << repeated;
    EXPECT_NE(repeated.find("strictly increasing"), std::string::npos) << repeated;
    EXPECT_THROW(dem::analysis::validate_b2_grid(std::vector<double>{0.0, 0.75, 0.25, 1.0}),
                 std::invalid_argument);
}

TEST(WeightedMean, RejectsNonFiniteGridPoint) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(dem::analysis::validate_b2_grid(std::vector<double>{0.0, nan, 1.0}),
                 std::invalid_argument);
}

TEST(WeightedMean, RejectsValuesOfTheWrongLength) {
    const auto msg = invalid_argument_message([] {
        dem::analysis::trapezoid_mean(std::vector<double>{0.0, 1.0}, std::vector<double>{1.0});
    });
    EXPECT_NE(msg.find("1 values for 2 grid points"), std::string::npos) << msg;
    EXPECT_THROW(dem::analysis::plain_mean(std::vector<double>{}), std::invalid_argument);
}

}  // namespace
