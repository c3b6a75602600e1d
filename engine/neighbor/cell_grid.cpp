#include "engine/neighbor/cell_grid.hpp"

#include <algorithm>
#include <bit>
#include <limits>
#include <string>
#include <utility>

#include <omp.h>

#include "engine/core/check.hpp"
#include "engine/core/even_share.hpp"
#include "engine/core/headroom.hpp"

namespace dem {
namespace {

constexpr double coordinate_limit = 1 << 20;  ///< cells along an axis [1]
constexpr double cell_margin = 1.0 + 1e-8;     ///< cell edge / cutoff [1]; see the header
constexpr int max_digit_bits = 11;  ///< 2048 buckets: one histogram fits in L1 [bits]
/// Runs longer than this (only in clouds far denser than DEM packings) use std::sort instead
/// of insertion sort, which would be quadratic in them [1].
constexpr std::size_t insertion_sort_limit = 32;

/// Sorts one lo's candidates by hi (their keys differ only there).
void sort_run(Candidate* first, Candidate* last) {
    if (static_cast<std::size_t>(last - first) > insertion_sort_limit) {
        std::sort(first, last);
        return;
    }
    for (Candidate* i = first + 1; i < last; ++i) {
        const Candidate c = *i;
        Candidate* j = i;
        for (; j > first && c.key.hi < (j - 1)->key.hi; --j) *j = *(j - 1);
        *j = c;
    }
}

}  // namespace

void CellGrid::sort_by_key(std::size_t n, std::uint64_t key_min, std::uint64_t key_max,
                           int threads) {
    const int bits = std::bit_width(key_max - key_min);
    if (bits == 0) return;  // one cell: storage order is already sorted
    const int passes = (bits + max_digit_bits - 1) / max_digit_bits;
    const int digit_bits = (bits + passes - 1) / passes;
    const std::size_t buckets = std::size_t{1} << digit_bits;
    const std::uint64_t digit_mask = buckets - 1;
    key_scratch_.resize(n);
    index_scratch_.resize(n);
    digit_count_.resize(buckets * static_cast<std::size_t>(threads));
#pragma omp parallel num_threads(threads)
    {
        const int t = omp_get_thread_num();
        const int team = omp_get_num_threads();
        const auto [begin, end] =
            even_share(n, static_cast<std::size_t>(t), static_cast<std::size_t>(team));
        std::uint32_t* count = digit_count_.data() + static_cast<std::size_t>(t) * buckets;
        for (int pass = 0; pass < passes; ++pass) {
            // Ping-pong between the two buffers; after an odd number of passes the result is
            // in the scratch pair, swapped back below.
            const bool even = pass % 2 == 0;
            const std::uint64_t* key_in = even ? key_.data() : key_scratch_.data();
            const std::uint32_t* index_in = even ? index_.data() : index_scratch_.data();
            std::uint64_t* key_out = even ? key_scratch_.data() : key_.data();
            std::uint32_t* index_out = even ? index_scratch_.data() : index_.data();
            const int shift = pass * digit_bits;
            std::fill(count, count + buckets, 0u);
            for (std::size_t k = begin; k < end; ++k) {
                ++count[((key_in[k] - key_min) >> shift) & digit_mask];
            }
#pragma omp barrier
#pragma omp single
            {
                // Slots in (digit, thread) order: each thread scatters its block to slots
                // after those of lower digits and of earlier blocks, which keeps the sort
                // stable and the same for any team size.
                std::uint32_t next = 0;
                for (std::size_t d = 0; d < buckets; ++d) {
                    for (int u = 0; u < team; ++u) {
                        std::uint32_t& c = digit_count_[static_cast<std::size_t>(u) * buckets + d];
                        const std::uint32_t here = c;
                        c = next;
                        next += here;
                    }
                }
            }
            for (std::size_t k = begin; k < end; ++k) {
                const std::uint32_t slot = count[((key_in[k] - key_min) >> shift) & digit_mask]++;
                key_out[slot] = key_in[k];
                index_out[slot] = index_in[k];
            }
#pragma omp barrier
        }
    }
    if (passes % 2 == 1) {
        key_.swap(key_scratch_);
        index_.swap(index_scratch_);
    }
}

void CellGrid::find_pairs(const std::vector<Vec3>& position, const std::vector<ParticleId>& id,
                          [[maybe_unused]] const std::vector<std::uint32_t>& index_of_id,
                          double cutoff, int threads, std::vector<Candidate>& out) {
    const std::size_t n = position.size();
    out.clear();
    if (n < 2) return;
#ifndef NDEBUG
    for (std::size_t k = 0; k < n; ++k) {
        DEM_ASSERT(id[k] < n && index_of_id[id[k]] == k,
                   "neighbour grid: index_of_id is not the inverse of id at storage index " +
                       std::to_string(k));
    }
#endif

    double x0 = position[0].x(), y0 = position[0].y(), z0 = position[0].z();
    double x1 = x0, y1 = y0, z1 = z0;
#pragma omp parallel for num_threads(threads) schedule(static) \
    reduction(min : x0, y0, z0) reduction(max : x1, y1, z1)
    for (std::size_t k = 0; k < n; ++k) {
        x0 = std::min(x0, position[k].x());
        y0 = std::min(y0, position[k].y());
        z0 = std::min(z0, position[k].z());
        x1 = std::max(x1, position[k].x());
        y1 = std::max(y1, position[k].y());
        z1 = std::max(z1, position[k].z());
    }
    const Vec3 lo(x0, y0, z0);
    const Vec3 hi(x1, y1, z1);
    const double inv_h = 1.0 / (cutoff * cell_margin);  // cells per metre [m^-1]
    const Vec3 extent = (hi - lo) * inv_h;                // [1]
    DEM_CHECK(extent.maxCoeff() < coordinate_limit,
              "neighbour grid: the particles span " + std::to_string((hi - lo).maxCoeff()) +
                  " m along an axis, more than the supported " +
                  std::to_string(coordinate_limit * cutoff) + " m (a runaway particle?)");

    // Rounding is monotone, so no particle's (x − lo) inv_h exceeds `extent`: every cy + 1
    // lies in [1, ny − 2] and every cz + 1 in [1, nz − 2].
    const auto ny = static_cast<std::uint64_t>(extent.y()) + 3;
    const auto nz = static_cast<std::uint64_t>(extent.z()) + 3;
    key_.resize(n);
    index_.resize(n);
    std::uint64_t key_min = std::numeric_limits<std::uint64_t>::max();
    std::uint64_t key_max = 0;
#pragma omp parallel for num_threads(threads) schedule(static) \
    reduction(min : key_min) reduction(max : key_max)
    for (std::size_t k = 0; k < n; ++k) {
        const Vec3 c = (position[k] - lo) * inv_h;
        const std::uint64_t key = ((static_cast<std::uint64_t>(c.x()) + 1) * ny +
                                   static_cast<std::uint64_t>(c.y()) + 1) *
                                      nz +
                                  static_cast<std::uint64_t>(c.z()) + 1;
        key_[k] = key;
        index_[k] = static_cast<std::uint32_t>(k);
        key_min = std::min(key_min, key);
        key_max = std::max(key_max, key);
    }
    sort_by_key(n, key_min, key_max, threads);

    // Gathered copies, so that the pair loop reads contiguous memory.
    sorted_position_.resize(n);
    sorted_id_.resize(n);
    ParticleId id_max = 0;
#pragma omp parallel for num_threads(threads) schedule(static) reduction(max : id_max)
    for (std::size_t s = 0; s < n; ++s) {
        sorted_position_[s] = position[index_[s]];
        sorted_id_[s] = id[index_[s]];
        id_max = std::max(id_max, sorted_id_[s]);
    }
    DEM_CHECK(id_max < n, "neighbour grid: particle id " + std::to_string(id_max) +
                              " is not below the particle count " + std::to_string(n));
    cell_key_.clear();
    cell_begin_.clear();
    for (std::size_t s = 0; s < n; ++s) {
        if (s == 0 || key_[s] != key_[s - 1]) {
            cell_key_.push_back(key_[s]);
            cell_begin_.push_back(static_cast<std::uint32_t>(s));
        }
    }
    const std::size_t n_cells = cell_key_.size();
    cell_begin_.push_back(static_cast<std::uint32_t>(n));
    // Sentinels above every key end the walk's scans without bounds checks.
    cell_key_.insert(cell_key_.end(), 3, std::numeric_limits<std::uint64_t>::max());
    const std::uint64_t* cell_key = cell_key_.data();

    // Key offsets of the forward columns (cx, cy+1), (cx+1, cy−1), (cx+1, cy), (cx+1, cy+1);
    // each column is searched over cz − 1 … cz + 1, i.e. keys offset − 1 … offset + 1.
    const std::uint64_t plane = ny * nz;
    const std::uint64_t column_offset[4] = {nz, plane - nz, plane, plane + nz};
    const double cutoff2 = cutoff * cutoff;  // [m^2]
    per_thread_.resize(static_cast<std::size_t>(threads));
#pragma omp parallel num_threads(threads)
    {
        const int t = omp_get_thread_num();
        std::vector<Candidate>& mine = per_thread_[static_cast<std::size_t>(t)];
        mine.clear();
        // Blocks of about n / threads particles, cut at cell boundaries.
        const auto [s_begin, s_end] = even_share(n, static_cast<std::size_t>(t),
                                                 static_cast<std::size_t>(omp_get_num_threads()));
        const auto cell_at = [&](std::size_t s) {
            return static_cast<std::size_t>(
                std::lower_bound(cell_begin_.begin(), cell_begin_.begin() + n_cells, s) -
                cell_begin_.begin());
        };
        const std::size_t c_begin = cell_at(s_begin);
        const std::size_t c_end = cell_at(s_end);
        std::size_t column[4] = {};  // first cell of each forward column, monotone in c
        if (c_begin < c_end) {
            for (int j = 0; j < 4; ++j) {
                column[j] = static_cast<std::size_t>(
                    std::lower_bound(cell_key + c_begin, cell_key + n_cells,
                                     cell_key[c_begin] + column_offset[j] - 1) -
                    cell_key);
            }
        }
        const auto test = [&](std::uint32_t s, std::uint32_t u) {
            if ((sorted_position_[s] - sorted_position_[u]).squaredNorm() >= cutoff2) return;
            const ParticleId id_s = sorted_id_[s];
            const ParticleId id_u = sorted_id_[u];
            if (id_s < id_u) {
                mine.push_back({PairKey{id_s, id_u}, index_[s], index_[u]});
            } else {
                mine.push_back({PairKey{id_u, id_s}, index_[u], index_[s]});
            }
        };
        for (std::size_t c = c_begin; c < c_end; ++c) {
            const std::uint64_t key = cell_key[c];
            const std::uint32_t a_begin = cell_begin_[c];
            const std::uint32_t a_end = cell_begin_[c + 1];
            // The rest of this cell, then (cx, cy, cz+1) if occupied: it is the next cell.
            const std::uint32_t own_end = cell_key[c + 1] == key + 1 ? cell_begin_[c + 2] : a_end;
            for (std::uint32_t s = a_begin; s < a_end; ++s) {
                for (std::uint32_t u = s + 1; u < own_end; ++u) test(s, u);
            }
            for (int j = 0; j < 4; ++j) {
                const std::uint64_t low = key + column_offset[j] - 1;
                const std::uint64_t high = low + 2;
                // A pointer moves about one cell per cell walked. Mispredicted loop exits
                // cost more than the search itself, so two branch-free steps take the usual
                // cases and the loop rarely runs.
                std::size_t& first = column[j];
                first += cell_key[first] < low;
                first += cell_key[first] < low;
                while (cell_key[first] < low) ++first;
                // The keys are distinct, sorted and ≥ low from `first` on, so the cells of
                // this column are the first 0–3 of them that are ≤ high.
                const std::size_t last = first + (cell_key[first] <= high) +
                                         (cell_key[first + 1] <= high) +
                                         (cell_key[first + 2] <= high);
                const std::uint32_t b_begin = cell_begin_[first];
                const std::uint32_t b_end = cell_begin_[last];
                for (std::uint32_t s = a_begin; s < a_end; ++s) {
                    for (std::uint32_t u = b_begin; u < b_end; ++u) test(s, u);
                }
            }
        }
    }

    // Counting sort on lo. run_begin_[lo] first counts, then holds the end of lo's run; the
    // scatter fills each run from its end, leaving run_begin_[lo] at the run's start. Count
    // and scatter are serial: they take ~5 % of a one-thread call, and running them in
    // parallel would need atomics or a count array per thread.
    std::size_t total = 0;
    for (const auto& pairs : per_thread_) total += pairs.size();
    DEM_CHECK(total <= std::numeric_limits<std::uint32_t>::max(),
              "neighbour grid: " + std::to_string(total) + " pairs within the cutoff of " +
                  std::to_string(cutoff) + " m, more than 2^32 - 1 (a collapsed cloud?)");
    run_begin_.assign(n + 1, 0);
    for (const auto& pairs : per_thread_) {
        for (const Candidate& c : pairs) ++run_begin_[c.key.lo];
    }
    std::uint32_t end = 0;
    for (std::size_t lo_id = 0; lo_id <= n; ++lo_id) {
        end += run_begin_[lo_id];
        run_begin_[lo_id] = end;
    }
    resize_with_headroom(out, total);
    for (const auto& pairs : per_thread_) {
        for (const Candidate& c : pairs) out[--run_begin_[c.key.lo]] = c;
    }
#pragma omp parallel for num_threads(threads) schedule(static)
    for (std::size_t lo_id = 0; lo_id < n; ++lo_id) {
        sort_run(out.data() + run_begin_[lo_id], out.data() + run_begin_[lo_id + 1]);
    }
}

}  // namespace dem
