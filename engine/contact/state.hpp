#pragma once
/// Per-contact history (style.md §6, physics.md §3.0): stored once per pair, lo→hi
/// orientation (i = lo, j = hi). Components that are off leave their
/// fields untouched.

#include <type_traits>

#include "engine/core/vec3.hpp"

namespace dem {

struct ContactState {
    Vec3 pointer_lo = Vec3::Zero();  ///< n_i, space frame, unit [1]
    Vec3 pointer_hi = Vec3::Zero();  ///< n_j, space frame, unit [1]
    Vec3 normal = Vec3::Zero();      ///< n_c at the last evaluation (twist midpoint) [1]
    double twist = 0.0;              ///< φ [rad]
    double contact_ratio_sqrt = 0.0;  ///< x = sqrt(a/a0) at the last evaluation, Newton's start [1]
    bool in_contact = false;         ///< JKR hysteresis: created at δ ≥ 0, lives to δ < −δ_c
};

// Flat: doubles and a bool only (Eigen vectors are not formally trivially copyable, but
// have standard layout), so the struct maps directly to an HDF5 compound type.
static_assert(std::is_standard_layout_v<ContactState>);

}  // namespace dem
