// B_off-averaged tables of one per-task scalar over the campaign grid (physics.md §8.3, §8.6,
// §8.7 and §10.8): for each (model, v) column,
//
//     T[model][v] = (1/n_real) Σ_r Σ_b w_b A[task(r, model, v, b)],
//
// the mean over realizations of the B² quadrature (trapezoid by default, weighted_mean.hpp), for
// any scalar of /results: E_dis by mechanism, N_con, N_cut, f_gro, ... Per-task values come as
// one flat array in the campaign's task order (design.md §5):
//
//     task = ((realization·n_models + model)·n_v + v)·n_b + b
//
// Missing tasks are NaN (with_missing_as_nan turns a status mask into NaN). A (model, v)
// column with any missing (realization, B²) value yields NaN, never a partial average;
// complete_columns reports which columns are whole.
#pragma once

#include "analysis/weighted_mean.hpp"

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace dem::analysis {

/// The shape of a campaign's task list (design.md §5); all counts ≥ 1.
struct TaskGrid {
    std::size_t n_realizations = 1;  ///< independent aggregate pairs
    std::size_t n_models = 1;        ///< contact models
    std::size_t n_v = 1;             ///< collision velocities
    std::size_t n_b = 1;             ///< B_off² grid points

    /// Number of tasks, n_realizations·n_models·n_v·n_b.
    [[nodiscard]] std::size_t n_tasks() const;
    /// Flat task index ((realization·n_models + model)·n_v + v)·n_b + b; indices in range.
    [[nodiscard]] std::size_t task(std::size_t realization, std::size_t model, std::size_t v,
                                   std::size_t b) const;
};

/**
 * A copy of `values` with NaN wherever the task is not done, so that fill values of pending
 * or failed tasks can never enter an average.
 *
 * @param values     one value per task [any unit]
 * @param task_done  one flag per task: nonzero = done (the caller maps /tasks/status == 2)
 * @return           the values, NaN where task_done is 0 [unit of values]
 * @throws std::invalid_argument if the lengths differ
 */
std::vector<double> with_missing_as_nan(std::span<const double> values,
                                        std::span<const std::uint8_t> task_done);

/**
 * The B² mean of each (model, realization, v): C[model][realization][v] = Σ_b w_b
 * A[task(realization, model, v, b)], NaN if any of its B² values is NaN. Indexed by model first
 * so that C[model] is the list of per-realization curves that curve_statistics and
 * fragmentation_velocity_statistics (realizations.hpp) take.
 *
 * @param values  one value per task in task order [any unit], NaN = missing;
 *                precondition: values.size() == grid.n_tasks()
 * @param grid    the task grid
 * @param b_off2  B_off² grid [1]; precondition: valid (validate_b2_grid), length grid.n_b
 * @param rule    B² quadrature (default: the trapezoid, physics.md §10.8)
 * @return        [n_models][n_realizations][n_v] B² means [unit of values]
 * @throws std::invalid_argument on a size mismatch or a bad B² grid
 */
std::vector<std::vector<std::vector<double>>> b2_mean_curves(std::span<const double> values,
                                                             const TaskGrid& grid,
                                                             std::span<const double> b_off2,
                                                             B2Rule rule = B2Rule::Trapezoid);

/**
 * The table T[model][v]: the mean over realizations of the B² mean of a per-task scalar,
 * i.e. curve_statistics(b2_mean_curves(...)[model]).mean (realizations.hpp, whose
 * standard_error is the matching error table). NaN for every column with a missing
 * (realization, B²) value.
 *
 * @param values  one value per task in task order [any unit], NaN = missing;
 *                precondition: values.size() == grid.n_tasks()
 * @param grid    the task grid
 * @param b_off2  B_off² grid [1]; precondition: valid (validate_b2_grid), length grid.n_b
 * @param rule    B² quadrature (default: the trapezoid, physics.md §10.8)
 * @return        [n_models][n_v] table [unit of values]
 * @throws std::invalid_argument on a size mismatch or a bad B² grid
 */
std::vector<std::vector<double>> b2_mean_table(std::span<const double> values,
                                               const TaskGrid& grid,
                                               std::span<const double> b_off2,
                                               B2Rule rule = B2Rule::Trapezoid);

/**
 * Which (model, v) columns are complete: true when no value of the column (any realization,
 * any B²) is NaN, i.e. exactly where b2_mean_table is not NaN for finite data.
 *
 * @param values  one value per task in task order [any unit], NaN = missing;
 *                precondition: values.size() == grid.n_tasks()
 * @param grid    the task grid
 * @return        [n_models][n_v] flags
 * @throws std::invalid_argument if values.size() != grid.n_tasks()
 */
std::vector<std::vector<bool>> complete_columns(std::span<const double> values,
                                                const TaskGrid& grid);

}  // namespace dem::analysis
