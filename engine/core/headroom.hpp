#pragma once
/// Resizing with headroom, for arrays whose length creeps up between neighbour rebuilds.
///
/// std::vector::resize of a cleared vector reserves exactly the new size, so a candidate list
/// one pair longer than ever before is reallocated, copied and its fresh pages touched:
/// 98 page faults, 1.8 ms, at N_tot = 20,000 on the development VM, against 3 ms for the
/// whole neighbour search. Growing by a quarter at a time makes that rare.

#include <cstddef>
#include <vector>

namespace dem {

/// Resizes v to n elements; if v must grow beyond its capacity, reserves n + n/4 first.
template <class T, class Alloc>
void resize_with_headroom(std::vector<T, Alloc>& v, std::size_t n) {
    if (n > v.capacity()) v.reserve(n + n / 4);
    v.resize(n);
}

}  // namespace dem
