#pragma once
/**
 * Sliding spring with a critical displacement (physics.md §3.2, §3.4), [Wada2007]:
 *
 *   Δn = n_i − n_j,   ζ = r1 [ Δn − (Δn·n_c) n_c ]              displacement [m]
 *   U_s = ½ k_s |ζ|²                                            potential [J]
 *   F_i = + k_s r1 (Δn·n_c)/d · ζ,  F_j = −F_i                 force, exact gradient [N]
 *   M_i = − k_s r1 (n_i × ζ),  M_j = + k_s r1 (n_j × ζ)        torques [N m]
 *   if |ζ| > ζ_crit:  c = (1 − ζ_crit/|ζ|) ζ,
 *       n_i ← normalise(n_i − α_i c/(2r1)),  n_j ← normalise(n_j + α_j c/(2r1))
 *
 * k_s = 8 a0 G*, ζ_crit = (2 − ν) a0/(16π). The exact force makes the total angular momentum
 * conserved to round-off (ζ ∥ Δn_t).
 *
 * [Wada2007] K. Wada, H. Tanaka, T. Suyama, H. Kimura, T. Yamamoto, ApJ 661, 320 (2007),
 *            doi:10.1086/514332.
 */

#include <cmath>

#include "engine/contact/material.hpp"
#include "engine/contact/pointer.hpp"
#include "engine/core/vec3.hpp"

namespace dem {

struct SlidingSpring {
    double stiffness;              ///< k_s [N m^-1]
    double critical_displacement;  ///< ζ_crit [m]
    double radius;                 ///< r1 [m]

    static SlidingSpring from(const MaterialConstants& c) {
        return {c.sliding_stiffness, c.critical_sliding_displacement, c.input.radius};
    }

    /// ζ [m] for pointers n_i, n_j and contact normal n_c (all unit).
    Vec3 displacement(const Vec3& n_i, const Vec3& n_j, const Vec3& n_c) const {
        const Vec3 dn = n_i - n_j;
        return radius * (dn - dn.dot(n_c) * n_c);
    }

    /// ½ k x² [J] for a displacement magnitude x [m].
    double potential_of(double x) const { return 0.5 * stiffness * x * x; }

    /// U_s [J] for displacement ζ [m].
    double potential(const Vec3& zeta) const { return 0.5 * stiffness * zeta.squaredNorm(); }

    /// Moves the pointers back so |ζ| = ζ_crit (to first order) if |ζ| > ζ_crit; returns
    /// the overshoot |ζ| − ζ_crit [m] (0: no clamp).
    double clamp(Vec3& n_i, Vec3& n_j, const Vec3& n_c) const {
        const Vec3 zeta = displacement(n_i, n_j, n_c);
        const double z2 = zeta.squaredNorm();
        if (z2 <= critical_displacement * critical_displacement) return 0.0;
        const double z = std::sqrt(z2);
        const Vec3 c = (1.0 - critical_displacement / z) * zeta;  // excess [m]
        const double s = 1.0 / (2.0 * radius);
        n_i = shifted_pointer(n_i, c, s);
        n_j = shifted_pointer(n_j, c, -s);
        return z - critical_displacement;
    }

    /// Adds the sliding force on i [N] and the torques on i and j [N m] at centre distance
    /// d [m].
    void add(const Vec3& n_i, const Vec3& n_j, const Vec3& n_c, double d, Vec3& force_i,
             Vec3& torque_i, Vec3& torque_j) const {
        const Vec3 dn = n_i - n_j;
        const double dn_n = dn.dot(n_c);
        const Vec3 zeta = radius * (dn - dn_n * n_c);
        force_i += (stiffness * radius * dn_n / d) * zeta;
        torque_i -= (stiffness * radius) * n_i.cross(zeta);
        torque_j += (stiffness * radius) * n_j.cross(zeta);
    }
};

}  // namespace dem
