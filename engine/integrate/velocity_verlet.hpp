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
 * pointer is rotated by its particle's rotation exp(Δt [ω_half]×) (Rodrigues' formula): an
 * exact rotation, second-order accurate in Δt, that keeps pointers unit.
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

}  // namespace dem
