#pragma once
/**
 * Fragments of a collision outcome (physics.md §8.1–8.2, §10.11): the connected components of
 * the contact graph (live contacts only; proximity without a contact links nothing), the
 * largest one N_lar, the growth efficiency f_gro = (N_lar − N_tar)/N_pro and the spectrum.
 *
 * Union–find over particle indices with path compression and union by size (Tarjan 1975),
 * O((N + P) α(N)). Labels are then assigned by a scan in particle order, so the output does
 * not depend on the order of the pairs.
 *
 * [Tarjan1975] R. E. Tarjan, "Efficiency of a good but not linear set union algorithm",
 *              J. ACM 22, 215 (1975).
 */

#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

namespace dem {

/// The connected components of a contact graph.
struct Fragments {
    /// Component of each particle [1]: components are numbered 0, 1, … in the order of their
    /// lowest particle index, so particle 0 is always in component 0.
    std::vector<std::uint32_t> label;
    /// Number of particles in each component, indexed by label [1].
    std::vector<std::size_t> size;
    /// N_lar: the size of the largest component (0 for an empty graph) [1].
    std::size_t largest = 0;
    /// (size, number of components of that size), ascending in size; Σ size·count = N [1].
    std::vector<std::pair<std::size_t, std::size_t>> spectrum;
};

/// Connected components of the graph on particles 0 … n−1 whose edges are `pairs` (any
/// orientation, duplicates and self-pairs allowed). Throws SimulationError (DEM_CHECK) if a
/// pair names a particle ≥ n. Precondition: n < 2^32.
Fragments find_fragments(std::size_t n,
                         std::span<const std::pair<std::uint32_t, std::uint32_t>> pairs);

/// f_gro = (N_lar − N_tar)/N_pro [1], in [−1, 1] when N_lar ≤ N_tar + N_pro (physics.md §8.2).
/// Throws SimulationError (DEM_CHECK) unless n_pro > 0 and n_lar ≤ n_tar + n_pro.
double growth_efficiency(std::size_t n_lar, std::size_t n_tar, std::size_t n_pro);

}  // namespace dem
