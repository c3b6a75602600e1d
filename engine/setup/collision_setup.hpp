#pragma once
/**
 * The initial state of one aggregate–aggregate collision (physics.md §7.1–7.2, §10.5–10.6).
 *
 * 1. Centre target and projectile on their own centres of mass and rotate each by its own
 *    rotation (one uniform random rotation per aggregate per realization, physics.md §10.5).
 * 2. b_max = r_c,tar + r_c,pro, b_off = √(B_off²) b_max (physics.md §7.1).
 * 3. Centre-of-mass frame, equal-mass monomers: with N = N_tar + N_pro,
 *       projectile  y += +b_off N_tar/N,  v = +v_col N_tar/N x̂,
 *       target      y += −b_off N_pro/N,  v = −v_col N_pro/N x̂,
 *    which is ±b_off/2, ±v_col/2 for N_tar = N_pro and keeps the CM at rest at the origin.
 * 4. x-separation (physics.md §10.6): the projectile is moved by −s N_tar/N x̂ and the target by
 *    +s N_pro/N x̂ (CMs s apart), where s is the smallest value at which every inter-aggregate
 *    pair is at least D = 2r1 + margin apart and the projectile lies wholly behind:
 *       s = max over pairs with transverse (y, z) distance ρ < D of (x_pro − x_tar + √(D² − ρ²)),
 *    exact, found with a 2-D (y, z) cell grid of side ≥ D over the target. At s the closest
 *    pair is exactly D apart. If no pair has ρ < D the aggregates can never touch (a clean
 *    miss) and s puts the x-extents D apart: s = max x_pro − min x_tar + D.
 * All ω and internal velocities are zero (physics.md §7.2.6). Particles are stored target
 * first (0 … N_tar−1), then projectile.
 */

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "engine/contact/material.hpp"
#include "engine/core/vec3.hpp"

namespace dem {

/// The parameters of one collision.
struct CollisionParams {
    double v_col = 0.0;                           ///< relative speed v_col [m s^-1]; finite and > 0
    double b_off2 = 0.0;                          ///< B_off² = (b_off/b_max)² [1]; in [0, 1]
    Quat target_rotation = Quat::Identity();      ///< applied to the centred target [1]
    Quat projectile_rotation = Quat::Identity();  ///< applied to the centred projectile [1]
    /// Closest inter-aggregate gap at the start, beyond contact, in units of r1 [1]
    /// (physics.md §10.6: 0.5); finite and ≥ 0.
    double separation_margin = 0.5;
};

/// The initial state of a collision.
struct CollisionSetup {
    std::vector<Vec3> positions;       ///< target first, then projectile [m]
    std::vector<Vec3> velocities;      ///< [m s^-1]
    std::vector<std::uint8_t> origin;  ///< 0 target, 1 projectile [1]
    std::size_t n_tar = 0;             ///< N_tar [1]
    std::size_t n_pro = 0;             ///< N_pro [1]
    double b_max = 0.0;                ///< r_c,tar + r_c,pro [m]
    double b_off = 0.0;                ///< √(B_off²) b_max [m]
    double separation = 0.0;           ///< s: x-distance of the two CMs [m]
};

/// One uniform random rotation for each aggregate of a realization.
struct AggregateRotations {
    Quat target;      ///< [1]
    Quat projectile;  ///< [1]
};

/// The two rotations of a realization from RandomStream(seed, 0): target first, then
/// projectile. Give every realization its own seed (e.g. derive_seed(campaign_seed, id)).
AggregateRotations realization_rotations(std::uint64_t seed);

/// Builds the initial state from unrotated aggregates `target` and `projectile` (positions
/// [m], any origin) of monomers of radius r1 = material.input.radius. Deterministic.
/// Throws ConfigError, listing every problem with its parameter, value and allowed range, if
/// v_col is not finite and > 0, B_off² is not in [0, 1], either aggregate is empty, a rotation
/// is not a finite non-zero quaternion (it is normalised), or separation_margin is not finite
/// and ≥ 0.
CollisionSetup setup_collision(std::span<const Vec3> target, std::span<const Vec3> projectile,
                               const MaterialConstants& material, const CollisionParams& params);

}  // namespace dem
