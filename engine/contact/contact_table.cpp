#include "engine/contact/contact_table.hpp"

#include <algorithm>
#include <bit>
#include <string>

#include "engine/core/check.hpp"
#include "engine/core/headroom.hpp"

namespace dem {

void ContactTable::keep_tangential_history(bool keep) {
    states_.tangential = keep;
    states_.resize(states_.size());
}

void ContactTable::rebuild(const std::vector<Candidate>& candidates, std::size_t n_particles,
                           std::size_t block_particles, int threads) {
    const std::size_t n_new = candidates.size();
    resize_with_headroom(new_keys_, n_new);
    resize_with_headroom(lo_index_, n_new);
    resize_with_headroom(hi_index_, n_new);
    resize_with_headroom(from_old_, n_new);

    // The merge only finds, for each new entry, the old entry it continues; the histories
    // are then copied field by field (ContactArrays::gather), one plain loop per field
    // instead of twelve indirect copies per entry (0.44 ms less per rebuild at N_tot = 2e4).
    std::size_t old = 0;
    for (std::size_t k = 0; k < n_new; ++k) {
        const PairKey key = candidates[k].key;
        DEM_ASSERT(k == 0 || candidates[k - 1].key < key, "candidates must be sorted, unique");
        while (old < keys_.size() && keys_[old] < key) {
            DEM_CHECK(states_.in_contact[old] == 0,
                      "neighbour rebuild dropped the live contact (" +
                          std::to_string(keys_[old].lo) + ", " + std::to_string(keys_[old].hi) +
                          "): the neighbour cutoff is smaller than 2 r1 + δ_c + skin");
            ++old;
        }
        const bool kept = old < keys_.size() && keys_[old] == key;
        from_old_[k] = kept ? static_cast<std::uint32_t>(old) : ContactArrays::no_entry;
        old += kept ? 1 : 0;
        new_keys_[k] = key;
        lo_index_[k] = candidates[k].lo_index;
        hi_index_[k] = candidates[k].hi_index;
    }
    for (; old < keys_.size(); ++old) {
        DEM_CHECK(states_.in_contact[old] == 0,
                  "neighbour rebuild dropped the live contact (" + std::to_string(keys_[old].lo) +
                      ", " + std::to_string(keys_[old].hi) +
                      "): the neighbour cutoff is smaller than 2 r1 + δ_c + skin");
    }
    new_states_.tangential = states_.tangential;
    new_states_.resize(n_new);
    new_states_.gather(states_, from_old_.data(), threads);
    keys_.swap(new_keys_);
    states_.swap(new_states_);

    lo_offsets_.assign(n_particles + 1, 0);
    for (std::size_t e = 0; e < n_new; ++e) ++lo_offsets_[lo_index_[e] + 1];
    for (std::size_t p = 0; p < n_particles; ++p) lo_offsets_[p + 1] += lo_offsets_[p];

    DEM_CHECK(block_particles >= 1, "block_particles must be >= 1");
    const std::size_t n_blocks = (n_particles + block_particles - 1) / block_particles;
    // A particle's block by a shift where the block size is a power of two (Simulation's
    // is): four 64-bit divisions per entry were a quarter of this function's time.
    const bool power_of_two = std::has_single_bit(block_particles);
    const int shift = std::countr_zero(block_particles);
    auto block_of = [&](std::uint32_t p) {
        return power_of_two ? std::size_t{p} >> shift : std::size_t{p} / block_particles;
    };
    auto crosses = [&](std::size_t e) { return block_of(lo_index_[e]) != block_of(hi_index_[e]); };
    crossing_offsets_.assign(n_blocks + 1, 0);
    for (std::size_t e = 0; e < n_new; ++e) {
        if (crosses(e)) ++crossing_offsets_[block_of(hi_index_[e]) + 1];
    }
    for (std::size_t b = 0; b < n_blocks; ++b) crossing_offsets_[b + 1] += crossing_offsets_[b];
    resize_with_headroom(crossing_entries_, crossing_offsets_[n_blocks]);
    std::vector<std::uint32_t>& fill = new_fill_;
    fill.assign(crossing_offsets_.begin(), crossing_offsets_.end() - 1);
    for (std::size_t e = 0; e < n_new; ++e) {
        if (crosses(e)) {
            crossing_entries_[fill[block_of(hi_index_[e])]++] = static_cast<std::uint32_t>(e);
        }
    }
}

std::size_t ContactTable::count_in_contact() const {
    return static_cast<std::size_t>(
        std::count(states_.in_contact.begin(), states_.in_contact.end(), std::uint8_t{1}));
}

}  // namespace dem
