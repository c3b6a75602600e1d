#pragma once
/**
 * Kick–drift–kick velocity Verlet for translation and rotation of spheres (physics.md §5.2):
 *
 *   v ← v + ½Δt F/m1,   ω ← ω + ½Δt M/I1        (kick)
 *   x ← x + Δt v                               (drift)
 *   pointers ← exp(Δt [ω]×) pointers           (exact rotation by the half-step ω)
 *   F, M ← forces(x, pointers)                 (Simulation)
 *   v ← v + ½Δt F/m1,   ω ← ω + ½Δt M/I1        (kick)
 *
 * Spheres have isotropic inertia, so ω needs no orientation to integrate and each contact
 * pointer is rotated by its particle's rotation over the step. rotation_matrix() is the
 * exact exp(Δt [ω_half]×) (Rodrigues' formula); cayley_rotate() applies the Cayley transform
 * (I − [θ/2]×)⁻¹(I + [θ/2]×) to a vector: exactly orthogonal, equal to exp([θ]×) up to
 * O(|θ|³), i.e. a second-order step, without trigonometry. The step loop uses the Cayley
 * form on each pointer, straight from the half-step ω; with |θ| = |ω|Δt ≲ 1e-2 the two
 * differ by |θ|³/12 ≈ 1e-7 rad per step, far below the O(Δt²) error of the scheme itself.
 */

#include <cmath>

#include "engine/core/vec3.hpp"

namespace dem {

/// Rotation matrix exp([θ]×) for rotation vector θ [rad] (Rodrigues' formula):
/// R = I + (sin|θ|/|θ|) [θ]× + ((1 − cos|θ|)/|θ|²) [θ]×², with series for small |θ|.
inline Mat3 rotation_matrix(const Vec3& theta) {
    const double t2 = theta.squaredNorm();
    double a;  // sin t / t
    double b;  // (1 − cos t) / t²
    if (t2 < 1e-8) {  // series to O(t⁴): error below 1e-17 relative
        a = 1.0 - t2 / 6.0;
        b = 0.5 - t2 / 24.0;
    } else {
        const double t = std::sqrt(t2);
        a = std::sin(t) / t;
        b = (1.0 - std::cos(t)) / t2;
    }
    Mat3 k;
    k << 0.0, -theta.z(), theta.y(),  //
        theta.z(), 0.0, -theta.x(),   //
        -theta.y(), theta.x(), 0.0;
    return Mat3::Identity() + a * k + b * (k * k);
}

/// The Cayley rotation for rotation vector θ [rad] applied to n, without forming the matrix
/// R = I + 2/(1 + |h|²) ([h]× + [h]×²), h = θ/2: R n = n + 2/(1 + |h|²) (h × n + h × (h × n)).
/// Orthogonal to round-off; approximates exp([θ]×) n to O(|θ|³).
inline Vec3 cayley_rotate(const Vec3& theta, const Vec3& n) {
    const Vec3 h = 0.5 * theta;
    const Vec3 hn = h.cross(n);
    return n + (2.0 / (1.0 + h.squaredNorm())) * (hn + h.cross(hn));
}

}  // namespace dem
