// The fragmentation threshold v_fra: the collision velocity at which the B_off-averaged growth
// efficiency ⟨f_gro⟩(v_col) falls through zero (physics.md §8.4 and §10.8). Between the grid
// points i and i+1 that bracket the FIRST sign change of ⟨f_gro⟩ from + to −, interpolate
// linearly in log10 v:
//
//     log v_fra = log v_i + (log v_{i+1} − log v_i) · f_i/(f_i − f_{i+1})
//
// Zeros on the grid. A value that is exactly 0 has neither sign, so the rule is made precise:
// a + → − sign change is a point i with f_i > 0 followed, after a run of zero or more points
// with f exactly 0, by a point j with f_j < 0.
//   - No zeros between them (j = i+1): the interpolation above, so f_i > 0 > f_{i+1}.
//   - Zeros between them: ⟨f_gro⟩ reaches 0 on the grid, and v_fra is the FIRST of those grid
//     velocities, v_{i+1}, returned exactly (the formula applied to the pair (i+1, j) gives
//     the same point, since f_{i+1} = 0).
//   - A run of zeros that is not followed by a negative value (+, 0, +, or + then 0 up to the
//     end of the grid) only touches zero: it is not a sign change, and the search goes on.
//   - Zeros or negative values before the first positive value are not a + → − change either.
// NaN (a missing column) at any point up to and including j makes the result NaN, because the
// missing value could hide an earlier crossing; NaN after the first crossing is irrelevant.
#pragma once

#include <span>

namespace dem::analysis {

/**
 * v_fra by the rule above: log-linear interpolation at the first + → − sign change of
 * ⟨f_gro⟩(v_col).
 *
 * @param v_col       collision velocities [m s^-1]; preconditions: every value finite and > 0,
 *                    strictly increasing (the grid may be non-uniform in log v)
 * @param f_gro_mean  ⟨f_gro⟩ at each velocity [1]; same length as `v_col`; NaN = missing
 * @return            v_fra [m s^-1]; quiet NaN when there is no + → − sign change on the grid
 *                    (fewer than two points included) or a NaN value precedes it
 * @throws std::invalid_argument if the velocity grid breaks a precondition (the message names
 *         the index, the value and the rule) or the lengths differ
 */
double fragmentation_velocity(std::span<const double> v_col, std::span<const double> f_gro_mean);

}  // namespace dem::analysis
