// The impact-parameter average over B² = B_off², physics.md §8.3 and §10.8:
//
//     ⟨A⟩ = ∫₀¹ 2B dB A(B) = ∫₀¹ d(B²) A(B²) ≈ Σ_k w_k A_k
//
// with trapezoid weights on the B² grid x_0 = 0 < x_1 < … < x_{n−1} = 1 (uneven grids too):
//
//     w_0 = (x_1 − x_0)/2,   w_k = (x_{k+1} − x_{k−1})/2,   w_{n−1} = (x_{n−1} − x_{n−2})/2,
//
// so Σ w_k = 1 and the rule is exact for A linear in B². On the paper's 13-point grid B² = k/12
// this gives 1/24 at both ends and 1/12 inside. The plain mean (1/n each), which the paper may
// have used instead (physics.md §10.8), is reported beside it (B2Rule::Plain).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace dem::analysis {

/**
 * Checks that `b_off2` is a usable B² grid: at least 2 points, strictly increasing, first
 * point exactly 0 and last point exactly 1 (all finite).
 *
 * @param b_off2  B_off² grid [1]
 * @throws std::invalid_argument naming the offending index, value and rule otherwise
 */
void validate_b2_grid(std::span<const double> b_off2);

/**
 * Trapezoid weights in B² on the grid `b_off2` (see the file comment); they sum to 1.
 *
 * @param b_off2  B_off² grid [1]; precondition: validate_b2_grid passes
 * @return        w_k [1], one per grid point
 * @throws std::invalid_argument if the grid is not valid
 */
std::vector<double> trapezoid_weights(std::span<const double> b_off2);

/// Which quadrature in B² a table uses: the trapezoid (the paper's rule here) or 1/n each.
enum class B2Rule { Trapezoid, Plain };

/**
 * The weights of `rule` on the grid `b_off2`: trapezoid_weights(b_off2), or 1/n at each of the
 * n points for B2Rule::Plain. The grid is validated in both cases.
 *
 * @param b_off2  B_off² grid [1]; precondition: validate_b2_grid passes
 * @param rule    the quadrature
 * @return        w_k [1], one per grid point, summing to 1
 * @throws std::invalid_argument if the grid is not valid
 */
std::vector<double> b2_weights(std::span<const double> b_off2, B2Rule rule);

/**
 * Σ_k w_k A_k. A NaN value (a missing task) makes the result NaN; it is never skipped.
 *
 * @param weights  w_k [1]
 * @param values   A_k [any unit]; precondition: same length as `weights`
 * @return         the weighted sum [unit of A]
 * @throws std::invalid_argument if the lengths differ
 */
double weighted_mean(std::span<const double> weights, std::span<const double> values);

/**
 * The trapezoid mean ⟨A⟩ in B² (physics.md §8.3), i.e. weighted_mean(trapezoid_weights(b_off2),
 * values). NaN values propagate.
 *
 * @param b_off2  B_off² grid [1]; precondition: validate_b2_grid passes
 * @param values  A_k at each grid point [any unit]; precondition: same length as `b_off2`
 * @return        ⟨A⟩ [unit of A]
 * @throws std::invalid_argument on a bad grid or mismatched lengths
 */
double trapezoid_mean(std::span<const double> b_off2, std::span<const double> values);

/**
 * The plain mean (1/n) Σ_k A_k, reported beside the trapezoid mean (physics.md §10.8).
 * NaN values propagate.
 *
 * @param values  A_k [any unit]; precondition: non-empty
 * @return        the mean [unit of A]
 * @throws std::invalid_argument if `values` is empty
 */
double plain_mean(std::span<const double> values);

}  // namespace dem::analysis
