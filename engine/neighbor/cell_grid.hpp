#pragma once
/**
 * Cell-list neighbour search (physics.md §5.3, design.md §6). Proposes every pair closer than
 * a cutoff as a Candidate; it keeps no history (that is ContactTable's job).
 *
 * Particles are binned in cubic cells of edge ≥ cutoff, the occupied cells are found through
 * an open-addressing hash of their integer coordinates (so the domain may grow without
 * bound as fragments fly apart), and each particle is compared with the 27 cells around its
 * own. Output is sorted by PairKey whatever the number of threads.
 */

#include <cstdint>
#include <vector>

#include "engine/contact/contact_table.hpp"
#include "engine/core/ids.hpp"
#include "engine/core/vec3.hpp"

namespace dem {

class CellGrid {
public:
    /**
     * All pairs with centre distance < cutoff [m], sorted by key, into `out`.
     * position[k], id[k]: storage index k; index_of_id[id] = storage index.
     * threads ≥ 1. Throws SimulationError if the particle cloud spans more than 2^20 cells
     * along an axis (about 0.2 m at r1 = 0.1 µm).
     */
    void find_pairs(const std::vector<Vec3>& position, const std::vector<ParticleId>& id,
                    const std::vector<std::uint32_t>& index_of_id, double cutoff, int threads,
                    std::vector<Candidate>& out);

private:
    struct Slot {
        std::uint64_t key;    ///< packed cell coordinates + 1 (0 = empty)
        std::uint32_t begin;  ///< first position in sorted_
        std::uint32_t end;    ///< one past the last
    };
    const Slot* find(std::uint64_t key) const;

    std::vector<std::uint64_t> cell_key_;                   // per storage index
    std::vector<std::pair<std::uint64_t, std::uint32_t>> order_;  // (key, storage index)
    std::vector<std::uint32_t> sorted_;                     // storage indices by cell
    std::vector<Slot> table_;
    std::uint64_t mask_ = 0;
    std::vector<std::vector<Candidate>> per_thread_;
};

}  // namespace dem
