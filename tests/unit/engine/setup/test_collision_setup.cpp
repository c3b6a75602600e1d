// Unit tests of engine/setup/collision_setup: impact parameter, the initial x-separation
// (checked by brute force), CM frame, velocities, rotations and input validation.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/core/errors.hpp"
#include "engine/setup/bpca.hpp"
#include "engine/setup/collision_setup.hpp"

namespace dem {
namespace {

const MaterialConstants& ice() {
    static const MaterialConstants mc = MaterialConstants::from(Material::ice());
    return mc;
}

const std::vector<Vec3>& target() {
    static const std::vector<Vec3> x = build_bpca(600, 11, ice()).positions;
    return x;
}
const std::vector<Vec3>& projectile() {
    static const std::vector<Vec3> x = build_bpca(350, 12, ice()).positions;
    return x;
}

// Positions are ≲ 40 r1 from the origin: shifting and rotating them rounds at ~1e-14 r1.
constexpr double distance_tolerance_r1 = 1.0e-10;
// Sums of ~1e3 terms of size ~40 r1 (or v_col): relative rounding ≲ 1e-13 of the scale.
constexpr double sum_relative_tolerance = 1.0e-12;

struct Summary {
    Vec3 cm_tar = Vec3::Zero(), cm_pro = Vec3::Zero(), cm = Vec3::Zero();
    Vec3 momentum = Vec3::Zero();  // Σ v (equal masses) [m s^-1]
    double closest = 1e300;        // closest inter-aggregate pair [m]
};

Summary summarise(const CollisionSetup& s) {
    Summary out;
    for (std::size_t k = 0; k < s.positions.size(); ++k) {
        (s.origin[k] == 0 ? out.cm_tar : out.cm_pro) += s.positions[k];
        out.cm += s.positions[k];
        out.momentum += s.velocities[k];
    }
    out.cm_tar /= static_cast<double>(s.n_tar);
    out.cm_pro /= static_cast<double>(s.n_pro);
    out.cm /= static_cast<double>(s.positions.size());
    for (std::size_t i = 0; i < s.n_tar; ++i) {
        for (std::size_t j = s.n_tar; j < s.positions.size(); ++j) {
            out.closest = std::min(out.closest, (s.positions[i] - s.positions[j]).norm());
        }
    }
    return out;
}

CollisionParams params(double v_col, double b_off2, std::uint64_t rotation_seed) {
    CollisionParams p;
    p.v_col = v_col;
    p.b_off2 = b_off2;
    const AggregateRotations r = realization_rotations(rotation_seed);
    p.target_rotation = r.target;
    p.projectile_rotation = r.projectile;
    return p;
}

TEST(CollisionSetup, ImpactParameterIsTheFractionOfBMax) {
    const double b_max = characteristic_radius(target()) + characteristic_radius(projectile());
    for (double b2 : {0.0, 0.25, 0.5, 1.0}) {
        const CollisionSetup s =
            setup_collision(target(), projectile(), ice(), params(20.0, b2, 3));
        EXPECT_DOUBLE_EQ(s.b_max, b_max);
        EXPECT_DOUBLE_EQ(s.b_off, std::sqrt(b2) * b_max);
        const Summary m = summarise(s);
        const Vec3 offset = m.cm_pro - m.cm_tar;  // projectile CM relative to target CM [m]
        EXPECT_NEAR(offset.y(), s.b_off, sum_relative_tolerance * b_max) << "B² = " << b2;
        EXPECT_NEAR(offset.z(), 0.0, sum_relative_tolerance * b_max) << "B² = " << b2;
        EXPECT_NEAR(offset.x(), -s.separation, sum_relative_tolerance * b_max) << "B² = " << b2;
    }
}

TEST(CollisionSetup, ClosestInterAggregatePairIsAtContactPlusMargin) {
    const double r1 = ice().input.radius;
    for (double b2 : {0.0, 1.0 / 12.0, 0.5, 0.75}) {
        for (std::uint64_t seed : {1u, 2u}) {
            const CollisionSetup s =
                setup_collision(target(), projectile(), ice(), params(30.0, b2, seed));
            const Summary m = summarise(s);
            EXPECT_NEAR(m.closest / r1, 2.5, distance_tolerance_r1)
                << "B² = " << b2 << ", seed " << seed;
        }
    }
}

TEST(CollisionSetup, SeparationMarginIsAParameter) {
    const double r1 = ice().input.radius;
    CollisionParams p = params(30.0, 0.3, 4);
    p.separation_margin = 2.0;
    const Summary m = summarise(setup_collision(target(), projectile(), ice(), p));
    EXPECT_NEAR(m.closest / r1, 4.0, distance_tolerance_r1);
}

TEST(CollisionSetup, ProjectileApproachesFromBehind) {
    // every projectile particle that can ever meet a target particle (ρ < 2r1) is behind it
    const double r1 = ice().input.radius;
    const CollisionSetup s = setup_collision(target(), projectile(), ice(), params(30.0, 0.5, 5));
    for (std::size_t i = 0; i < s.n_tar; ++i) {
        for (std::size_t j = s.n_tar; j < s.positions.size(); ++j) {
            const Vec3 d = s.positions[i] - s.positions[j];
            if (d.y() * d.y() + d.z() * d.z() < 4.0 * r1 * r1) {
                ASSERT_GT(d.x(), 0.0) << "pair (" << i << ", " << j << ")";
            }
        }
    }
    EXPECT_GT(s.velocities[s.n_tar].x(), s.velocities[0].x());
}

TEST(CollisionSetup, CentreOfMassIsAtRestAtTheOrigin) {
    for (double b2 : {0.0, 0.6}) {
        const CollisionSetup s =
            setup_collision(target(), projectile(), ice(), params(50.0, b2, 6));
        const Summary m = summarise(s);
        const double n = static_cast<double>(s.positions.size());
        EXPECT_LT(m.cm.norm(), sum_relative_tolerance * s.b_max) << "B² = " << b2;
        EXPECT_LT(m.momentum.norm(), sum_relative_tolerance * 50.0 * n) << "B² = " << b2;
    }
}

TEST(CollisionSetup, VelocitiesAreMassWeightedAndDifferByVcol) {
    constexpr double v_col = 12.59;  // [m s^-1]
    const CollisionSetup s = setup_collision(target(), projectile(), ice(), params(v_col, 0.2, 7));
    const double n = static_cast<double>(s.n_tar + s.n_pro);
    for (std::size_t k = 0; k < s.positions.size(); ++k) {
        const Vec3 expected = s.origin[k] == 0
                                  ? Vec3(-v_col * static_cast<double>(s.n_pro) / n, 0, 0)
                                  : Vec3(v_col * static_cast<double>(s.n_tar) / n, 0, 0);
        // one product and one quotient, in either order: within 2 ulp
        ASSERT_LT((s.velocities[k] - expected).norm(), 4e-16 * v_col) << "particle " << k;
    }
    EXPECT_NEAR(s.velocities.back().x() - s.velocities.front().x(), v_col, 1e-14 * v_col);
}

TEST(CollisionSetup, EqualAggregatesGetHalfTheSpeedAndHalfTheOffsetEach) {
    const CollisionSetup s = setup_collision(target(), target(), ice(), params(40.0, 0.5, 8));
    EXPECT_EQ(s.velocities.front().x(), -20.0);
    EXPECT_EQ(s.velocities.back().x(), 20.0);
    const Summary m = summarise(s);
    EXPECT_NEAR(m.cm_pro.y(), 0.5 * s.b_off, sum_relative_tolerance * s.b_max);
    EXPECT_NEAR(m.cm_tar.y(), -0.5 * s.b_off, sum_relative_tolerance * s.b_max);
}

TEST(CollisionSetup, OrderAndOriginFlags) {
    const CollisionSetup s = setup_collision(target(), projectile(), ice(), params(10.0, 0.0, 9));
    ASSERT_EQ(s.n_tar, target().size());
    ASSERT_EQ(s.n_pro, projectile().size());
    ASSERT_EQ(s.positions.size(), s.n_tar + s.n_pro);
    ASSERT_EQ(s.velocities.size(), s.positions.size());
    for (std::size_t k = 0; k < s.origin.size(); ++k) {
        EXPECT_EQ(s.origin[k], k < s.n_tar ? 0 : 1) << "particle " << k;
    }
}

TEST(CollisionSetup, RotationsAreRigidAndApplied) {
    const double r1 = ice().input.radius;
    const CollisionSetup plain =
        setup_collision(target(), projectile(), ice(), CollisionParams{10.0, 0.0});
    const CollisionSetup turned =
        setup_collision(target(), projectile(), ice(), params(10.0, 0.0, 10));
    // internal distances survive the rotation; the shape as seen from outside changes
    for (std::size_t k = 1; k < plain.n_tar; ++k) {
        const double d0 = (plain.positions[k] - plain.positions[0]).norm();
        const double d1 = (turned.positions[k] - turned.positions[0]).norm();
        ASSERT_NEAR(d0 / r1, d1 / r1, distance_tolerance_r1) << "particle " << k;
    }
    EXPECT_GT((plain.positions[1] - turned.positions[1]).norm(), r1);
    // the bonds (2r1 − δ0 ≈ 1.99 r1) stay contacts and nothing else becomes one
    EXPECT_EQ(bonded_pairs(turned.positions, 2.0 * r1).size(),
              (plain.n_tar - 1) + (plain.n_pro - 1));
}

TEST(CollisionSetup, RealizationRotationsAreDeterministicAndDistinct) {
    const AggregateRotations a = realization_rotations(77), b = realization_rotations(77);
    EXPECT_EQ(a.target.coeffs(), b.target.coeffs());
    EXPECT_EQ(a.projectile.coeffs(), b.projectile.coeffs());
    EXPECT_NE(a.target.coeffs(), a.projectile.coeffs());
    EXPECT_NE(a.target.coeffs(), realization_rotations(78).target.coeffs());
}

TEST(CollisionSetup, HeadOnTwoSpheresStartAtContactPlusMargin) {
    const double r1 = ice().input.radius;
    const std::vector<Vec3> one = {Vec3(1e-6, 2e-6, 3e-6)};
    const CollisionSetup s = setup_collision(one, one, ice(), CollisionParams{10.0, 0.7});
    EXPECT_EQ(s.b_max, 0.0);
    EXPECT_NEAR(s.separation / r1, 2.5, 1e-15);
    EXPECT_NEAR(s.positions[0].x() / r1, 1.25, 1e-15);
    EXPECT_NEAR(s.positions[1].x() / r1, -1.25, 1e-15);
    EXPECT_EQ(s.positions[0].y(), 0.0);
}

TEST(CollisionSetup, ClearMissKeepsTheExtentsApart) {
    // Two dimers along x: r_g = L/2, b_max = √(5/3) L ≈ 2.57 r1 > 2.5 r1, so at B² = 1 no pair
    // is ever within 2.5 r1 transversely; the x-extents are put 2.5 r1 apart.
    const double r1 = ice().input.radius;
    const double L = 2.0 * r1 - ice().equilibrium_compression;
    const std::vector<Vec3> dimer = {Vec3(0, 0, 0), Vec3(L, 0, 0)};
    const CollisionSetup s = setup_collision(dimer, dimer, ice(), CollisionParams{10.0, 1.0});
    ASSERT_GT(s.b_off, 2.5 * r1);
    const double x_pro_max = std::max(s.positions[2].x(), s.positions[3].x());
    const double x_tar_min = std::min(s.positions[0].x(), s.positions[1].x());
    EXPECT_NEAR((x_tar_min - x_pro_max) / r1, 2.5, 1e-12);
    EXPECT_GT(summarise(s).closest, 2.5 * r1);
}

std::string error_of(std::span<const Vec3> tar, std::span<const Vec3> pro,
                     const CollisionParams& p) {
    try {
        setup_collision(tar, pro, ice(), p);
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}

TEST(CollisionSetup, BadInputsThrowNamingTheParameter) {
    for (double v : {0.0, -1.0, std::nan(""), HUGE_VAL}) {
        const std::string msg = error_of(target(), projectile(), CollisionParams{v, 0.5});
        EXPECT_NE(msg.find("v_col = "), std::string::npos) << "v_col = " << v << ": " << msg;
    }
    for (double b2 : {-0.1, 1.5, std::nan("")}) {
        const std::string msg = error_of(target(), projectile(), CollisionParams{10.0, b2});
        EXPECT_NE(msg.find("b_off2 = "), std::string::npos) << "b_off2 = " << b2 << ": " << msg;
        EXPECT_NE(msg.find("[0, 1]"), std::string::npos) << msg;
    }
    EXPECT_NE(error_of({}, projectile(), CollisionParams{10.0, 0.0}).find("target"),
              std::string::npos);
    EXPECT_NE(error_of(target(), {}, CollisionParams{10.0, 0.0}).find("projectile"),
              std::string::npos);
    CollisionParams zero{10.0, 0.0};
    zero.projectile_rotation = Quat(0, 0, 0, 0);
    EXPECT_NE(error_of(target(), projectile(), zero).find("projectile_rotation"),
              std::string::npos);
    // every problem is reported at once
    const std::string all = error_of(target(), projectile(), CollisionParams{-1.0, 2.0});
    EXPECT_NE(all.find("v_col"), std::string::npos) << all;
    EXPECT_NE(all.find("b_off2"), std::string::npos) << all;
}

}  // namespace
}  // namespace dem
