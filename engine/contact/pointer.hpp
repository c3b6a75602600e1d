#pragma once
/**
 * Contact pointers (physics.md §3.0): unit vectors fixed in each particle's body, pointing from
 * its centre towards the contact point; n_i = −n_c and n_j = +n_c at creation.
 *
 * shifted_pointer moves a pointer by −s·c and renormalises, with the first-order compensation
 * α = 1/[1 − (n·ĉ)²] for the part of the shift lost in the renormalisation ([Wada2007]
 * appendix, as read in physics.md §3.4):  n ← normalise(n − α s c).
 */

#include "engine/core/vec3.hpp"

namespace dem {

/// normalise(n − α s c) with α = 1/[1 − (n·ĉ)²]; n unit, c ≠ 0 and not parallel to n.
inline Vec3 shifted_pointer(const Vec3& n, const Vec3& c, double s) {
    const double c2 = c.squaredNorm();
    const double nc = n.dot(c);
    const double alpha = 1.0 / (1.0 - nc * nc / c2);
    return (n - (alpha * s) * c).normalized();
}

}  // namespace dem
