#pragma once
/// Contiguous, near-equal shares of n items over `parts` threads.

#include <cstddef>
#include <utility>

namespace dem {

/// Thread t's share [begin, end) of n items split into `parts` (≥ 1) contiguous blocks, in
/// thread order; the shares cover [0, n) once.
inline std::pair<std::size_t, std::size_t> even_share(std::size_t n, std::size_t t,
                                                      std::size_t parts) {
    return {n * t / parts, n * (t + 1) / parts};
}

}  // namespace dem
