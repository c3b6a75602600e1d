#pragma once
/**
 * Rolling spring with a critical displacement (physics.md §3.1, §3.4), [Wada2007]:
 *
 *   ξ = R (n_i + n_j)                                  displacement [m], R = r1/2
 *   U_r = ½ k_r |ξ|²                                   potential [J]
 *   M_i = − k_r R² (n_i × n_j),  M_j = + k_r R² (n_i × n_j)   torques [N m]; no force
 *   if |ξ| > ξ_crit:  c = (1 − ξ_crit/|ξ|) ξ,
 *       n_i ← normalise(n_i − α_i c/r1),  n_j ← normalise(n_j − α_j c/r1)
 *
 * k_r = 4 F_c/R = 12πγ; critical torque 4 F_c ξ_crit.
 *
 * [Wada2007] K. Wada, H. Tanaka, T. Suyama, H. Kimura, T. Yamamoto, ApJ 661, 320 (2007),
 *            doi:10.1086/514332.
 */

#include <cmath>

#include "engine/contact/material.hpp"
#include "engine/contact/pointer.hpp"
#include "engine/core/vec3.hpp"

namespace dem {

struct RollingSpring {
    double stiffness;              ///< k_r [N m^-1]
    double critical_displacement;  ///< ξ_crit [m]
    double reduced_radius;         ///< R [m]

    static RollingSpring from(const MaterialConstants& c) {
        return {c.rolling_stiffness, c.input.critical_rolling_displacement, c.reduced_radius};
    }

    /// ξ [m] for pointers n_i, n_j (unit).
    Vec3 displacement(const Vec3& n_i, const Vec3& n_j) const { return reduced_radius * (n_i + n_j); }

    /// ½ k x² [J] for a displacement magnitude x [m].
    double potential_of(double x) const { return 0.5 * stiffness * x * x; }

    /// U_r [J] for displacement ξ [m].
    double potential(const Vec3& xi) const { return 0.5 * stiffness * xi.squaredNorm(); }

    /// Moves both pointers back so |ξ| = ξ_crit (to first order) if |ξ| > ξ_crit; returns
    /// the overshoot |ξ| − ξ_crit [m] (0: no clamp).
    double clamp(Vec3& n_i, Vec3& n_j) const {
        const Vec3 xi = displacement(n_i, n_j);
        const double x2 = xi.squaredNorm();
        if (x2 <= critical_displacement * critical_displacement) return 0.0;
        const double x = std::sqrt(x2);
        const Vec3 c = (1.0 - critical_displacement / x) * xi;  // excess [m]
        const double s = 1.0 / (2.0 * reduced_radius);           // 1/r1
        n_i = shifted_pointer(n_i, c, s);
        n_j = shifted_pointer(n_j, c, s);
        return x - critical_displacement;
    }

    /// Adds the rolling torques on i and j [N m].
    void add(const Vec3& n_i, const Vec3& n_j, Vec3& torque_i, Vec3& torque_j) const {
        const Vec3 m = (stiffness * reduced_radius * reduced_radius) * n_i.cross(n_j);
        torque_i -= m;
        torque_j += m;
    }
};

}  // namespace dem
