// Statistics across independent realizations (aggregate pairs, physics.md §10.5): the mean and
// the standard error of the mean of per-realization values,
//
//     mean = (1/n) Σ_r x_r,   s² = Σ_r (x_r − mean)² / (n − 1),   stderr = s / sqrt(n),
//
// with stderr = 0 for n = 1. Applied point by point to per-realization curves such as
// ⟨f_gro⟩(v_col) (physics.md §8.3), and to the per-realization v_fra (physics.md §8.4, §10.8).
//
// Missing values. A NaN in a curve is a missing task: that point's mean and stderr are NaN, so
// a gap is never averaged over silently. A NaN v_fra is different: it is a legitimate outcome
// ("no + → − sign change on the grid", or a gap before it), so those realizations are
// excluded from the v_fra statistics and counted in `n_excluded`. Note that the mean over the
// remaining realizations is then conditional on a crossing having been found.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace dem::analysis {

/// Mean and standard error of a sample, with the number of values used and left out.
struct SampleStatistics {
    double mean = 0.0;             ///< sample mean [unit of the values]
    double standard_error = 0.0;   ///< s/sqrt(n), 0 for n = 1 [unit of the values]
    std::size_t n_used = 0;        ///< values that entered the statistics
    std::size_t n_excluded = 0;    ///< values left out (NaN v_fra); 0 where NaN propagates
};

/// Point-by-point statistics of per-realization curves.
struct CurveStatistics {
    std::vector<double> mean;            ///< mean over realizations at each point [unit of y]
    std::vector<double> standard_error;  ///< standard error at each point [unit of y]
};

/**
 * Mean and standard error of `values`. A NaN value makes both NaN (nothing is excluded).
 *
 * @param values  one value per realization [any unit]; precondition: non-empty
 * @return        mean and stderr [unit of the values]; n_used = values.size(), n_excluded = 0
 * @throws std::invalid_argument if `values` is empty
 */
SampleStatistics sample_statistics(std::span<const double> values);

/**
 * Mean and standard error of the finite values of `values`; NaN values are excluded and
 * counted in n_excluded. If every value is NaN, mean and stderr are NaN and n_used = 0.
 *
 * @param values  one value per realization [any unit], NaN = no value
 * @return        statistics of the non-NaN values [unit of the values]
 */
SampleStatistics sample_statistics_excluding_nan(std::span<const double> values);

/**
 * Point-by-point mean and standard error over realizations of `curves[r][i]`; a NaN in any
 * realization makes that point NaN.
 *
 * @param curves  one curve per realization [any unit]; preconditions: at least one curve, all
 *                of the same length
 * @return        mean and stderr at each point i [unit of the curves]
 * @throws std::invalid_argument if there is no curve or the lengths differ
 */
CurveStatistics curve_statistics(const std::vector<std::vector<double>>& curves);

/// v_fra of each realization and their statistics.
struct FragmentationVelocityStatistics {
    std::vector<double> per_realization;  ///< v_fra of each realization, NaN = none [m s^-1]
    SampleStatistics statistics;          ///< over the non-NaN v_fra [m s^-1]
};

/**
 * v_fra of each realization's ⟨f_gro⟩(v_col) curve (fragmentation_velocity, threshold.hpp),
 * then their mean and standard error, NaN v_fra excluded and counted (see the file comment).
 * The v_fra of the realization-mean curve, if wanted as well, is
 * fragmentation_velocity(v_col, curve_statistics(curves).mean).
 *
 * @param v_col   collision velocities [m s^-1]; preconditions as for fragmentation_velocity
 * @param curves  ⟨f_gro⟩(v_col) per realization [1]; each of the length of `v_col`
 * @return        per-realization v_fra and their statistics [m s^-1]
 * @throws std::invalid_argument on a bad velocity grid or a curve of the wrong length
 */
FragmentationVelocityStatistics fragmentation_velocity_statistics(
    std::span<const double> v_col, const std::vector<std::vector<double>>& curves);

}  // namespace dem::analysis
