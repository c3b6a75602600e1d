#include "engine/neighbor/cell_grid.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <omp.h>

#include "engine/core/check.hpp"

namespace dem {
namespace {

constexpr int coordinate_bits = 21;
constexpr std::int64_t coordinate_limit = std::int64_t{1} << (coordinate_bits - 1);
constexpr std::uint64_t coordinate_mask = (std::uint64_t{1} << coordinate_bits) - 1;

/// Cell coordinates (each in [0, 2^21 − 2]) packed into one key; + 1 keeps 0 free as "empty".
std::uint64_t pack(std::int64_t cx, std::int64_t cy, std::int64_t cz) {
    return ((static_cast<std::uint64_t>(cx) << (2 * coordinate_bits)) |
            (static_cast<std::uint64_t>(cy) << coordinate_bits) | static_cast<std::uint64_t>(cz)) +
           1;
}

std::uint64_t mix(std::uint64_t k) {  // SplitMix64 finaliser as a hash
    k ^= k >> 30;
    k *= 0xbf58476d1ce4e5b9ULL;
    k ^= k >> 27;
    k *= 0x94d049bb133111ebULL;
    k ^= k >> 31;
    return k;
}

}  // namespace

const CellGrid::Slot* CellGrid::find(std::uint64_t key) const {
    for (std::uint64_t h = mix(key) & mask_;; h = (h + 1) & mask_) {
        const Slot& s = table_[h];
        if (s.key == key) return &s;
        if (s.key == 0) return nullptr;
    }
}

void CellGrid::find_pairs(const std::vector<Vec3>& position, const std::vector<ParticleId>& id,
                          const std::vector<std::uint32_t>& index_of_id, double cutoff,
                          int threads, std::vector<Candidate>& out) {
    const std::size_t n = position.size();
    out.clear();
    if (n < 2) return;

    Vec3 lo = position[0];
    Vec3 hi = position[0];
    for (const Vec3& x : position) {
        lo = lo.cwiseMin(x);
        hi = hi.cwiseMax(x);
    }
    const double inv_h = 1.0 / cutoff;  // cells per metre [m^-1]
    const Vec3 extent = (hi - lo) * inv_h;
    DEM_CHECK(extent.maxCoeff() < static_cast<double>(coordinate_limit),
              "neighbour grid: the particles span " + std::to_string((hi - lo).maxCoeff()) +
                  " m along an axis, more than the supported " +
                  std::to_string(static_cast<double>(coordinate_limit) * cutoff) +
                  " m (a runaway particle?)");

    // Coordinates shifted by one so that the neighbour offsets −1 stay non-negative.
    cell_key_.resize(n);
    order_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
        const Vec3 c = (position[k] - lo) * inv_h;
        const auto cx = static_cast<std::int64_t>(c.x()) + 1;
        const auto cy = static_cast<std::int64_t>(c.y()) + 1;
        const auto cz = static_cast<std::int64_t>(c.z()) + 1;
        cell_key_[k] = pack(cx, cy, cz);
        order_[k] = {cell_key_[k], static_cast<std::uint32_t>(k)};
    }
    std::sort(order_.begin(), order_.end());

    std::size_t n_cells = 0;
    for (std::size_t k = 0; k < n; ++k) {
        if (k == 0 || order_[k].first != order_[k - 1].first) ++n_cells;
    }
    std::size_t capacity = 16;
    while (capacity < 2 * n_cells) capacity *= 2;
    table_.assign(capacity, Slot{0, 0, 0});
    mask_ = capacity - 1;
    sorted_.resize(n);
    for (std::size_t k = 0; k < n;) {
        std::size_t e = k;
        while (e < n && order_[e].first == order_[k].first) {
            sorted_[e] = order_[e].second;
            ++e;
        }
        std::uint64_t h = mix(order_[k].first) & mask_;
        while (table_[h].key != 0) h = (h + 1) & mask_;
        table_[h] = Slot{order_[k].first, static_cast<std::uint32_t>(k), static_cast<std::uint32_t>(e)};
        k = e;
    }

    const double cutoff2 = cutoff * cutoff;
    per_thread_.resize(static_cast<std::size_t>(threads));
#pragma omp parallel num_threads(threads)
    {
        std::vector<Candidate>& mine = per_thread_[static_cast<std::size_t>(omp_get_thread_num())];
        mine.clear();
        // Static schedule over ids: thread t gets the t-th contiguous block of ids, so the
        // blocks concatenated in thread order are sorted by lo.
#pragma omp for schedule(static)
        for (std::size_t lo_id = 0; lo_id < n; ++lo_id) {
            const std::uint32_t a = index_of_id[lo_id];
            const std::uint64_t key = cell_key_[a] - 1;
            const auto cx = static_cast<std::int64_t>(key >> (2 * coordinate_bits));
            const auto cy = static_cast<std::int64_t>((key >> coordinate_bits) & coordinate_mask);
            const auto cz = static_cast<std::int64_t>(key & coordinate_mask);
            const std::size_t first = mine.size();
            for (std::int64_t dx = -1; dx <= 1; ++dx) {
                for (std::int64_t dy = -1; dy <= 1; ++dy) {
                    for (std::int64_t dz = -1; dz <= 1; ++dz) {
                        const Slot* s = find(pack(cx + dx, cy + dy, cz + dz));
                        if (s == nullptr) continue;
                        for (std::uint32_t q = s->begin; q < s->end; ++q) {
                            const std::uint32_t b = sorted_[q];
                            if (id[b] <= lo_id) continue;
                            if ((position[a] - position[b]).squaredNorm() >= cutoff2) continue;
                            mine.push_back({PairKey{static_cast<ParticleId>(lo_id), id[b]}, a, b});
                        }
                    }
                }
            }
            std::sort(mine.begin() + static_cast<std::ptrdiff_t>(first), mine.end());
        }
    }
    std::size_t total = 0;
    for (const auto& v : per_thread_) total += v.size();
    out.reserve(total);
    for (const auto& v : per_thread_) out.insert(out.end(), v.begin(), v.end());
}

}  // namespace dem
