// Momentum and angular momentum in every model (physics.md §9.1, style.md §12).
#include <gtest/gtest.h>

#include "tests/support/builders.hpp"
#include "tests/support/clusters.hpp"

namespace dem {
namespace {

const MaterialConstants ice = MaterialConstants::from(Material::ice());

class Conservation : public ::testing::TestWithParam<std::pair<bool, double>> {};

TEST_P(Conservation, LinearAndAngularMomentumToRoundOff) {
    const auto [friction, t_vis] = GetParam();
    // An oblique collision (offset 0.8 µm) so the angular momentum is large and the
    // tangential springs, clamps and rotations all work.
    Simulation sim(test::ice_config(friction, t_vis), test::cluster_collision(150, 30.0, 8e-7, ice));
    const Vec3 p0 = test::total_momentum(sim);
    const Vec3 l0 = test::total_angular_momentum(sim);
    // Scales for round-off: one particle's momentum, and that times the cluster size.
    const double p_scale = ice.mass * 30.0;
    const double l_scale = p_scale * 2e-6 * 300;
    sim.run(6000);
    EXPECT_GT(sim.ledger().connections, 20);
    // 300 particles × 6000 steps of sums of O(1e-16) relative rounding: 1e-10 is ample and
    // still 1e6 below what a missing force term would give.
    EXPECT_LT((test::total_momentum(sim) - p0).norm(), 1e-10 * p_scale);
    EXPECT_LT((test::total_angular_momentum(sim) - l0).norm(), 1e-10 * l_scale)
        << "needs the exact sliding force of physics.md §3.2";
    if (!friction) {
        for (const Vec3& w : sim.particles().angular_velocity) ASSERT_EQ(w, Vec3::Zero());
        for (const Vec3& m : sim.particles().torque) ASSERT_EQ(m, Vec3::Zero());
    }
}

INSTANTIATE_TEST_SUITE_P(AllFourModels, Conservation,
                         ::testing::Values(std::pair{true, 0.0}, std::pair{true, 6e-12},
                                           std::pair{false, 0.0}, std::pair{false, 6e-12}));

}  // namespace
}  // namespace dem
