#pragma once
/**
 * ContactTable: the candidate pairs proposed by the neighbour search, each with its contact
 * history (style.md §6). Entries are sorted by PairKey, so iterating in entry order fixes the
 * order of every force sum. Simulation keys pairs by storage index, which it fixes at
 * construction in a canonical order (Morton cell, then id): results then depend neither on
 * the order particles were given in nor on the number of threads.
 *
 * rebuild(candidates) merges a new sorted candidate list in O(n): a pair already present
 * keeps its state, a new one starts from the default state, and a pair that is no longer a
 * candidate is dropped, which is legal only if it is not in contact (checked always: the
 * neighbour cutoff must cover 2 r1 + δ_c + skin). It also lists each particle's entries as
 * lo (lo_offsets) and, per block of particles, the entries that reach into the block from an
 * earlier one (crossing_entries).
 */

#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/contact/contact_arrays.hpp"
#include "engine/contact/state.hpp"
#include "engine/core/candidate.hpp"
#include "engine/core/ids.hpp"

namespace dem {

class ContactTable {
public:
    /// Replaces the candidate set (sorted by key, no duplicates), keeping state of pairs that
    /// stay; rebuilds the per-particle adjacency for n_particles particles, and the crossing
    /// lists for blocks of block_particles (≥ 1) particles; the histories are copied on
    /// `threads` OpenMP threads. Throws SimulationError if a pair in contact would be
    /// dropped.
    void rebuild(const std::vector<Candidate>& candidates, std::size_t n_particles,
                 std::size_t block_particles, int threads = 1);

    /// Whether the histories keep the pointer, normal and twist fields (the default); a model
    /// without tangential springs needs only the normal ones (ContactArrays::tangential).
    void keep_tangential_history(bool keep);

    std::size_t size() const { return keys_.size(); }
    const std::vector<PairKey>& keys() const { return keys_; }
    const std::vector<std::uint32_t>& lo_index() const { return lo_index_; }
    const std::vector<std::uint32_t>& hi_index() const { return hi_index_; }
    /// The contact histories, one array per field in entry order (ContactArrays).
    ContactArrays& states() { return states_; }
    const ContactArrays& states() const { return states_; }
    /// Entry e's history as one struct (a copy), and its replacement.
    ContactState state(std::size_t e) const { return states_.get(e); }
    void set_state(std::size_t e, const ContactState& s) { states_.set(e, s); }

    /// For a table keyed by storage index (entries sorted by lo_index), with the particles
    /// split into blocks of `block_particles` consecutive indices (rebuild's argument): the
    /// entries whose hi particle lies in block b and whose lo particle lies in an earlier
    /// block, in entry order, are crossing_entries()[crossing_offsets()[b] ..
    /// crossing_offsets()[b+1]). Every other entry of a block's particles has its lo in the
    /// block, i.e. lies in the block's lo range (lo_offsets), and comes after these in entry
    /// order: a block's force sums can then run in entry order with the block alone.
    const std::vector<std::uint32_t>& crossing_offsets() const { return crossing_offsets_; }
    const std::vector<std::uint32_t>& crossing_entries() const { return crossing_entries_; }

    /// For a table keyed by storage index (as Simulation keys it; entries are then sorted by
    /// lo_index): the entries of lo particle p are [lo_offsets()[p], lo_offsets()[p+1]).
    const std::vector<std::uint32_t>& lo_offsets() const { return lo_offsets_; }

    /// Number of entries in contact.
    std::size_t count_in_contact() const;

private:
    std::vector<PairKey> keys_;
    std::vector<std::uint32_t> lo_index_, hi_index_;
    ContactArrays states_;
    std::vector<std::uint32_t> lo_offsets_, crossing_offsets_, crossing_entries_;
    // Scratch for rebuild, kept to avoid reallocating.
    std::vector<PairKey> new_keys_;
    ContactArrays new_states_;
    std::vector<std::uint32_t> new_fill_;
    std::vector<std::uint32_t> from_old_;  ///< per new entry: the old entry it continues
};

}  // namespace dem
