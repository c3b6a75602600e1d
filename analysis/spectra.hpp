// Fragment mass spectra (physics.md §8.1, §8.5): the cumulative number of particles in
// fragments of at most N particles,
//
//     N_cum(≤N) = Σ_{fragments of size s ≤ N} s · count(s),     N_cum(≤N_tot) = N_tot,
//
// of one task from its (size, count) list (design.md §4, §5: /results/fragments[task] is K
// pairs, zero-padded), and its B² average ⟨N_cum(≤N)⟩ with the same weights as ⟨f_gro⟩
// (§8.3), taken N by N, then the mean over realizations, for /reduced/n_cum_mean.
//
// The common size set. N_cum of every task is a step function of N that only changes at the
// sizes that task contains, so the average of many tasks only changes at the sizes seen in
// any of them. common_sizes therefore returns every distinct size seen in a done task, plus
// N_tot: on that set the averaged curve is exact and lossless (between two listed sizes it is
// constant, below the first it is 0), and it ends at ⟨N_cum(≤N_tot)⟩ = N_tot.
#pragma once

#include "analysis/energy_tables.hpp"
#include "analysis/weighted_mean.hpp"

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace dem::analysis {

/**
 * N_cum(≤N) of one task at each N of `sizes`.
 *
 * @param fragment_pairs  the task's (size, count) pairs flattened, size0, count0, size1, ...,
 *                        in any order, as one row of /results/fragments [n_tasks, K, 2];
 *                        a pair with count 0 is padding and ignored; otherwise size ≥ 1 and
 *                        count ≥ 0 [particles, fragments]
 * @param sizes           the N at which to evaluate [particles]; precondition: strictly
 *                        increasing
 * @return                N_cum(≤N) at each size [particles]
 * @throws std::invalid_argument on an odd number of entries, a negative size or count, a
 *         fragment of size < 1 with count > 0, or sizes not strictly increasing
 */
std::vector<double> cumulative_counts(std::span<const std::int64_t> fragment_pairs,
                                      std::span<const std::int64_t> sizes);

/**
 * The common size set described in the file comment: every distinct fragment size with a
 * nonzero count in a done task, plus n_tot, ascending.
 *
 * @param fragments       /results/fragments flattened [n_tasks·pairs_per_task·2]
 * @param pairs_per_task  K, the number of (size, count) pairs per task
 * @param task_done       one flag per task, nonzero = done; tasks not done are ignored
 * @param n_tot           N_tot, particles per collision; precondition: ≥ 1 [particles]
 * @return                sizes, strictly increasing, the last one n_tot [particles]
 * @throws std::invalid_argument on inconsistent lengths, n_tot < 1, or a size above n_tot
 */
std::vector<std::int64_t> common_sizes(std::span<const std::int64_t> fragments,
                                       std::size_t pairs_per_task,
                                       std::span<const std::uint8_t> task_done,
                                       std::int64_t n_tot);

/**
 * ⟨N_cum(≤N)⟩[model][v][k]: for each size N = sizes[k], the mean over realizations of the B²
 * average of N_cum(≤N) (b2_mean_table, energy_tables.hpp). Tasks not done are missing, so a
 * (model, v) column with any missing task is NaN at every size. Each done task must hold
 * exactly n_tot particles (Σ size·count = n_tot), which is checked.
 *
 * @param fragments       /results/fragments flattened [n_tasks·pairs_per_task·2]
 * @param pairs_per_task  K, the number of (size, count) pairs per task
 * @param task_done       one flag per task, nonzero = done
 * @param grid            the task grid; grid.n_tasks() tasks
 * @param n_tot           N_tot [particles]
 * @param sizes           the N to evaluate at, strictly increasing, e.g. common_sizes(...)
 *                        [particles]
 * @param b_off2          B_off² grid [1], length grid.n_b
 * @param rule            B² quadrature (default: the trapezoid, physics.md §10.8)
 * @return                [n_models][n_v][sizes.size()] ⟨N_cum(≤N)⟩ [particles]
 * @throws std::invalid_argument on inconsistent lengths, a bad B² grid, a bad fragment list,
 *         or a done task whose fragments do not add up to n_tot (the message names the task)
 */
std::vector<std::vector<std::vector<double>>> cumulative_count_table(
    std::span<const std::int64_t> fragments, std::size_t pairs_per_task,
    std::span<const std::uint8_t> task_done, const TaskGrid& grid, std::int64_t n_tot,
    std::span<const std::int64_t> sizes, std::span<const double> b_off2,
    B2Rule rule = B2Rule::Trapezoid);

}  // namespace dem::analysis
