#include "analysis/energy_tables.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

namespace {

using dem::analysis::B2Rule;
using dem::analysis::TaskGrid;

// Sums of a few terms of size ≤ 200: a few ulps of 200.
constexpr double tol = 1e-12;
const double nan = std::numeric_limits<double>::quiet_NaN();

// 2 realizations × 2 models × 2 velocities × 3 B² points on B² = {0, 1/2, 1}
// (trapezoid weights 1/4, 1/2, 1/4).
const TaskGrid grid{2, 2, 2, 3};
const std::vector<double> b2{0.0, 0.5, 1.0};

/// A = 100·model + 10·v + realization + base[b] with base = {1, 2, 5}: its trapezoid mean over
/// B² is 100 m + 10 v + r + 2.5 (1/4 + 1 + 5/4), its plain mean 100 m + 10 v + r + 8/3.
std::vector<double> synthetic_values() {
    const double base[3] = {1.0, 2.0, 5.0};
    std::vector<double> a(grid.n_tasks());
    for (std::size_t r = 0; r < grid.n_realizations; ++r)
        for (std::size_t m = 0; m < grid.n_models; ++m)
            for (std::size_t v = 0; v < grid.n_v; ++v)
                for (std::size_t b = 0; b < grid.n_b; ++b)
                    a[grid.task(r, m, v, b)] = 100.0 * m + 10.0 * v + r + base[b];
    return a;
}

TEST(EnergyTables, TaskIndexFollowsTheCampaignOrder) {
    const TaskGrid g{2, 3, 4, 5};
    EXPECT_EQ(g.n_tasks(), 120u);
    EXPECT_EQ(g.task(0, 0, 0, 1), 1u);
    EXPECT_EQ(g.task(0, 0, 1, 0), 5u);
    EXPECT_EQ(g.task(0, 1, 0, 0), 20u);
    EXPECT_EQ(g.task(1, 0, 0, 0), 60u);
    EXPECT_EQ(g.task(1, 2, 3, 4), 119u);  // ((1·3 + 2)·4 + 3)·5 + 4
}

TEST(EnergyTables, TableIsTrapezoidMeanOverB2ThenMeanOverRealizations) {
    // mean over r ∈ {0, 1} adds 0.5: T[m][v] = 100 m + 10 v + 3
    const auto t = dem::analysis::b2_mean_table(synthetic_values(), grid, b2);
    ASSERT_EQ(t.size(), 2u);
    for (std::size_t m = 0; m < 2; ++m) {
        ASSERT_EQ(t[m].size(), 2u);
        for (std::size_t v = 0; v < 2; ++v) {
            EXPECT_NEAR(t[m][v], 100.0 * m + 10.0 * v + 3.0, tol) << "model " << m << " v " << v;
        }
    }
}

TEST(EnergyTables, PlainRuleGivesThePlainMean) {
    const auto t = dem::analysis::b2_mean_table(synthetic_values(), grid, b2, B2Rule::Plain);
    EXPECT_NEAR(t[1][1], 110.0 + 0.5 + 8.0 / 3.0, tol);
}

TEST(EnergyTables, CurvesAreIndexedModelRealizationVelocity) {
    const auto c = dem::analysis::b2_mean_curves(synthetic_values(), grid, b2);
    ASSERT_EQ(c.size(), 2u);           // models
    ASSERT_EQ(c[1].size(), 2u);        // realizations
    ASSERT_EQ(c[1][0].size(), 2u);     // velocities
    EXPECT_NEAR(c[1][0][1], 100.0 + 10.0 + 0.0 + 2.5, tol);
    EXPECT_NEAR(c[0][1][0], 1.0 + 2.5, tol);
}

TEST(EnergyTables, MissingB2ValueMakesOnlyItsColumnNaN) {
    auto a = synthetic_values();
    a[grid.task(0, 1, 0, 2)] = nan;
    const auto t = dem::analysis::b2_mean_table(a, grid, b2);
    EXPECT_TRUE(std::isnan(t[1][0]));
    EXPECT_NEAR(t[1][1], 113.0, tol);
    EXPECT_NEAR(t[0][0], 3.0, tol);
    const auto complete = dem::analysis::complete_columns(a, grid);
    EXPECT_FALSE(complete[1][0]);
    EXPECT_TRUE(complete[1][1]);
    EXPECT_TRUE(complete[0][0]);
    EXPECT_TRUE(complete[0][1]);
}

TEST(EnergyTables, MissingTaskInOneRealizationMakesTheColumnNaN) {
    auto a = synthetic_values();
    a[grid.task(1, 0, 1, 0)] = nan;
    const auto t = dem::analysis::b2_mean_table(a, grid, b2);
    EXPECT_TRUE(std::isnan(t[0][1]));
    EXPECT_FALSE(dem::analysis::complete_columns(a, grid)[0][1]);
}

TEST(EnergyTables, TasksNotDoneBecomeNaN) {
    const std::vector<std::uint8_t> done{1, 0, 1};
    const auto masked =
        dem::analysis::with_missing_as_nan(std::vector<double>{1.0, 0.0, 3.0}, done);
    EXPECT_EQ(masked[0], 1.0);
    EXPECT_TRUE(std::isnan(masked[1]));
    EXPECT_EQ(masked[2], 3.0);
    EXPECT_THROW(dem::analysis::with_missing_as_nan(std::vector<double>{1.0}, done),
                 std::invalid_argument);
}

TEST(EnergyTables, RejectsInconsistentSizes) {
    const auto a = synthetic_values();
    EXPECT_THROW(dem::analysis::b2_mean_table(std::vector<double>(5, 1.0), grid, b2),
                 std::invalid_argument);
    EXPECT_THROW(dem::analysis::b2_mean_table(a, grid, std::vector<double>{0.0, 1.0}),
                 std::invalid_argument);
    EXPECT_THROW(dem::analysis::b2_mean_table(a, grid, std::vector<double>{0.0, 0.5, 0.9}),
                 std::invalid_argument);
    EXPECT_THROW(dem::analysis::complete_columns(std::vector<double>{}, TaskGrid{1, 0, 1, 1}),
                 std::invalid_argument);
}

}  // namespace
