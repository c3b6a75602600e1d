#pragma once
/**
 * JKR normal interaction with contact hysteresis (physics.md §2).
 *
 *   δ = 2 r1 − d                                        compression [m]
 *   δ/δ0 = 3 (a/a0)² − 2 (a/a0)^(1/2)                    contact radius a(δ), largest root
 *   F_E = 4 F_c [ (a/a0)³ − (a/a0)^(3/2) ]               elastic force [N], > 0 repulsive
 *   U_n = 4·6^(1/3) F_c δ_c [ 4/5 (a/a0)⁵ − 4/3 (a/a0)^(7/2) + 1/3 (a/a0)² ]   potential [J]
 *
 * A pair becomes a contact when δ ≥ 0 and stays one until δ < −δ_c; between those events
 * the force follows this branch (valid for δ ≥ −δ_c, i.e. q = δ/δ0 ≥ −(9/16)^(1/3)).
 *
 * Inversion in closed form (physics.md §2.3), with x = sqrt(a/a0), q = δ/δ0, solving
 * 3x⁴ − 2x − q = 0:
 *   Δ = 1/1296 + q³/729,  y = cbrt(1/36 + √Δ) + cbrt(1/36 − √Δ),
 *   s = √(2y),  x = ½ [ s + √(−2y + 4/(3s)) ].
 *
 * [Johnson1971] K. L. Johnson, K. Kendall, A. D. Roberts, Proc. R. Soc. Lond. A 324, 301
 *               (1971), doi:10.1098/rspa.1971.0141.
 * [Wada2007]    K. Wada et al., ApJ 661, 320 (2007), doi:10.1086/514332, §2.1.
 * [Arakawa2023] S. Arakawa et al., A&A 670, L21 (2023), doi:10.1051/0004-6361/202245192,
 *               Appendix A.
 */

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include "engine/contact/material.hpp"

namespace dem {

namespace detail {
/// Real cube root to within 1 ulp or so, cheaper than std::cbrt: an exponent-division first
/// guess (relative error < 4 %) and three Halley steps y ← y (y³ + 2x)/(2y³ + x), each
/// cubing the relative error (4e-2 → 6e-5 → 2e-13 → round-off).
inline double cube_root(double x) {
    const double a = std::abs(x);
    if (a == 0.0 || !std::isfinite(a)) return x;
    double y = std::bit_cast<double>(std::bit_cast<std::uint64_t>(a) / 3 + 0x2A9F7893782DA1CEULL);
    for (int k = 0; k < 3; ++k) {
        const double y3 = y * y * y;
        y *= (y3 + 2.0 * a) / (2.0 * y3 + a);
    }
    return std::copysign(y, x);
}
}  // namespace detail

struct NormalJkr {
    double radius;              ///< r1 [m]
    double pull_off_force;      ///< F_c [N]
    double contact_radius0;     ///< a0 [m]
    double compression0;        ///< δ0 [m]
    double critical_compression;  ///< δ_c [m]

    static NormalJkr from(const MaterialConstants& c) {
        return {c.input.radius, c.pull_off_force, c.equilibrium_contact_radius,
                c.equilibrium_compression, c.critical_compression};
    }

    /// x = sqrt(a/a0) for dimensionless compression q = δ/δ0 ≥ −(9/16)^(1/3) [1].
    /// Rounding just below the limit is clamped to it (Δ ≥ 0, inner root ≥ 0).
    static double sqrt_contact_ratio(double q) {
        const double disc = std::max(0.0, 1.0 / 1296.0 + q * q * q / 729.0);  // Δ [1]
        const double root = std::sqrt(disc);
        const double y = detail::cube_root(1.0 / 36.0 + root) + detail::cube_root(1.0 / 36.0 - root);
        const double s = std::sqrt(2.0 * y);
        // −2y + 4/(3s) → 0 at q_min, where rounding can make it a tiny negative number.
        return 0.5 * (s + std::sqrt(std::max(0.0, -2.0 * y + 4.0 / (3.0 * s))));
    }

    /// x = sqrt(a/a0) at compression δ [m] (δ ≥ −δ_c).
    double sqrt_contact_ratio_at(double delta) const {
        return sqrt_contact_ratio(delta / compression0);
    }

    /// Contact radius a(δ) [m] for δ ≥ −δ_c [m].
    double contact_radius(double delta) const {
        const double x = sqrt_contact_ratio_at(delta);
        return contact_radius0 * x * x;
    }

    /// Elastic force F_E [N] (> 0 repulsive) from x = sqrt(a/a0).
    double force(double x) const {
        const double x3 = x * x * x;
        return 4.0 * pull_off_force * (x3 * x3 - x3);
    }

    /// Potential U_n [J] from x = sqrt(a/a0); U_n = 0 at a = 0.
    double potential(double x) const {
        const double x2 = x * x;
        const double x4 = x2 * x2;
        const double x7 = x4 * x2 * x;
        const double x10 = x4 * x4 * x2;
        return potential_prefactor() * (0.8 * x10 - 4.0 / 3.0 * x7 + x4 / 3.0);
    }

    /// 4·6^(1/3) F_c δ_c [J].
    double potential_prefactor() const {
        return 4.0 * std::cbrt(6.0) * pull_off_force * critical_compression;
    }

    /// The force where a contact breaks, F_E(−δ_c) = −5/9 F_c [N].
    double breaking_force() const { return force(sqrt_contact_ratio_at(-critical_compression)); }

    /// The potential where a contact breaks, U_n(−δ_c) = 4/45 F_c δ_c [J].
    double breaking_potential() const { return potential(sqrt_contact_ratio_at(-critical_compression)); }
};

}  // namespace dem
