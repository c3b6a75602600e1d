// Frame, permutation, neighbour-rebuild and thread-count invariance (style.md §12,
// design.md §4): the physics does not depend on how it is computed.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "engine/integrate/velocity_verlet.hpp"
#include "tests/support/builders.hpp"
#include "tests/support/clusters.hpp"

namespace dem {
namespace {

const MaterialConstants ice = MaterialConstants::from(Material::ice());
constexpr std::int64_t steps = 3000;

InitialState oblique() { return test::cluster_collision(120, 30.0, 6e-7, ice, 11); }
/// 800 particles: several of Simulation's 256-particle ledger chunks, split between threads.
InitialState oblique_several_chunks() { return test::cluster_collision(400, 30.0, 6e-7, ice, 11); }

/// Positions, velocities and angular velocities by id, after `steps` steps.
struct Final {
    std::vector<Vec3> x, v, w;
    EnergyLedger ledger;
};

Final run(const SimulationConfig& config, InitialState state) {
    Simulation sim(config, std::move(state));
    if (config.threads > 0) {
        EXPECT_EQ(sim.threads(), config.threads) << "the thread count must bite";
    }
    sim.run(steps);
    const auto& p = sim.particles();
    Final f{std::vector<Vec3>(p.size()), std::vector<Vec3>(p.size()), std::vector<Vec3>(p.size()),
            sim.ledger()};
    for (std::size_t k = 0; k < p.size(); ++k) {
        f.x[p.id[k]] = p.position[k];
        f.v[p.id[k]] = p.velocity[k];
        f.w[p.id[k]] = p.angular_velocity[k];
    }
    return f;
}

void expect_bitwise_equal(const Final& a, const Final& b, const char* what) {
    for (std::size_t k = 0; k < a.x.size(); ++k) {
        ASSERT_EQ(a.x[k], b.x[k]) << what << ": position of particle " << k;
        ASSERT_EQ(a.v[k], b.v[k]) << what << ": velocity of particle " << k;
        ASSERT_EQ(a.w[k], b.w[k]) << what << ": angular velocity of particle " << k;
    }
    for (const EnergyChannelInfo& channel : energy_channel_table) {
        EXPECT_EQ(a.ledger.dissipated[channel.channel], b.ledger.dissipated[channel.channel])
            << what << ": E_dis of channel " << channel.name;
    }
    EXPECT_EQ(a.ledger.connections, b.ledger.connections) << what;
    EXPECT_EQ(a.ledger.disconnections, b.ledger.disconnections) << what;
}

TEST(Invariance, PermutedStorageOrderGivesBitwiseEqualPhysics) {
    const InitialState base = oblique();
    InitialState shuffled;
    std::vector<std::size_t> order(base.position.size());
    std::iota(order.begin(), order.end(), 0);
    std::reverse(order.begin(), order.end());
    std::rotate(order.begin(), order.begin() + 37, order.end());
    for (const std::size_t k : order) {
        shuffled.position.push_back(base.position[k]);
        shuffled.velocity.push_back(base.velocity[k]);
        shuffled.id.push_back(static_cast<ParticleId>(k));
    }
    for (const double t_vis : {0.0, 6e-12}) {
        const auto config = test::ice_config(true, t_vis);
        expect_bitwise_equal(run(config, base), run(config, shuffled), "permutation");
    }
}

TEST(Invariance, RebuildingNeighboursEveryStepGivesBitwiseEqualTrajectory) {
    // Non-contact candidates contribute exact zeros and contacts keep their key order, so
    // the candidate set changes nothing.
    auto every_step = test::ice_config(true);
    every_step.rebuild_interval = 1;
    const auto when_needed = test::ice_config(true);
    expect_bitwise_equal(run(when_needed, oblique_several_chunks()),
                         run(every_step, oblique_several_chunks()), "rebuild");
}

TEST(Invariance, AfterEveryRebuildTheNeighbourListHoldsExactlyThePairsWithinTheCutoff) {
    // The list is filtered from an outer list that is rebuilt less often (Simulation::
    // rebuild_neighbors); at 100 m/s the clusters drift past several outer builds. Checked
    // against all pairs, by storage index, at the rebuild's positions.
    const auto config = test::ice_config(true);
    Simulation sim(config, test::cluster_collision(120, 100.0, 6e-7, ice, 11));
    const double r1 = ice.input.radius;
    const double cutoff = 2.0 * r1 + ice.critical_compression + config.skin * r1;  // [m]
    std::int64_t checked = 0;
    for (std::int64_t k = 0; k < 3000; ++k) {
        const std::int64_t before = sim.neighbor_rebuilds();
        sim.step();
        if (sim.neighbor_rebuilds() == before) continue;
        const std::vector<Vec3>& x = sim.particles().position;
        std::vector<PairKey> expected;
        for (std::uint32_t i = 0; i < x.size(); ++i) {
            for (std::uint32_t j = i + 1; j < x.size(); ++j) {
                if ((x[i] - x[j]).squaredNorm() < cutoff * cutoff) expected.push_back({i, j});
            }
        }
        ASSERT_EQ(sim.contacts().keys(), expected) << "rebuild at step " << k + 1;
        ++checked;
    }
    EXPECT_GE(checked, 30) << "the collision must outrun the skin many times";
}

TEST(Invariance, OneAndTwoThreadsGiveBitwiseEqualResults) {
    for (const bool friction : {true, false}) {
        auto one = test::ice_config(friction, 6e-12);
        auto two = one;
        two.threads = 2;
        two.particles_per_thread = 0;  // 800 particles: force the second thread
        expect_bitwise_equal(run(one, oblique_several_chunks()), run(two, oblique_several_chunks()),
                             "threads");
    }
}

TEST(Invariance, RigidRotationAndTranslationRotateTheResult) {
    // Round-off differs between frames, and a collision amplifies it; over 3000 steps the
    // trajectories stay within 1e-6 of a particle radius (measured ~1e-9 r1), far below any
    // frame-dependent physics error (which would be O(r1)).
    const Mat3 rot = rotation_matrix(Vec3(0.3, -1.1, 0.7));
    const Vec3 shift(3e-6, -1e-6, 5e-7);
    const InitialState base = oblique();
    InitialState moved = base;
    for (std::size_t k = 0; k < base.position.size(); ++k) {
        moved.position[k] = rot * base.position[k] + shift;
        moved.velocity[k] = rot * base.velocity[k];
    }
    const auto config = test::ice_config(true);
    const Final a = run(config, base);
    const Final b = run(config, moved);
    const double r1 = ice.input.radius;
    for (std::size_t k = 0; k < a.x.size(); ++k) {
        ASSERT_LT((rot * a.x[k] + shift - b.x[k]).norm(), 1e-6 * r1) << "particle " << k;
        ASSERT_LT((rot * a.v[k] - b.v[k]).norm(), 1e-6 * 30.0) << "particle " << k;
    }
    EXPECT_EQ(a.ledger.connections, b.ledger.connections);
    EXPECT_NEAR(a.ledger.dissipated.total(), b.ledger.dissipated.total(),
                1e-9 * a.ledger.dissipated.total());
}

}  // namespace
}  // namespace dem
