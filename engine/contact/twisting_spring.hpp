#pragma once
/**
 * Twisting spring with a critical angle (physics.md §3.3, §3.4, §10.10), [Wada2007]:
 *
 *   dφ/dt = (ω_i − ω_j)·n_c;  here φ += Δt (ω_i − ω_j)_(t+Δt/2) · n_c,mid    angle [rad]
 *   U_t = ½ k_t φ²                                                        potential [J]
 *   M_i = − k_t φ n_c,  M_j = + k_t φ n_c                                 torques [N m]
 *   if |φ| > φ_crit:  φ ← sign(φ) φ_crit     (both signs; one public code tests only φ > 0)
 *
 * k_t = 16/3 G' a0³ with G' = G/2; φ_crit = 1/(16π).
 *
 * [Wada2007] K. Wada, H. Tanaka, T. Suyama, H. Kimura, T. Yamamoto, ApJ 661, 320 (2007),
 *            doi:10.1086/514332.
 */

#include <cmath>

#include "engine/contact/material.hpp"
#include "engine/core/vec3.hpp"

namespace dem {

struct TwistingSpring {
    double stiffness;       ///< k_t [N m rad^-2]
    double critical_angle;  ///< φ_crit [rad]

    static TwistingSpring from(const MaterialConstants& c) {
        return {c.twisting_stiffness, c.critical_twisting_angle};
    }

    /// U_t [J] for twist φ [rad].
    double potential(double phi) const { return 0.5 * stiffness * phi * phi; }

    /// Clamps φ to [−φ_crit, φ_crit]; returns the overshoot |φ| − φ_crit [rad] (0: none).
    double clamp(double& phi) const {
        const double overshoot = std::abs(phi) - critical_angle;
        if (overshoot <= 0.0) return 0.0;
        phi = std::copysign(critical_angle, phi);
        return overshoot;
    }

    /// Adds the twisting torques on i and j [N m] for twist φ [rad] about n_c.
    void add(double phi, const Vec3& n_c, Vec3& torque_i, Vec3& torque_j) const {
        const Vec3 m = (stiffness * phi) * n_c;
        torque_i -= m;
        torque_j += m;
    }
};

}  // namespace dem
