#pragma once
/// Stable particle identities and the key of a pair (style.md §6).

#include <cstdint>

namespace dem {

/// A particle's stable id: 0 … N−1, independent of where the particle is stored.
using ParticleId = std::uint32_t;

/// An unordered pair stored in its canonical orientation lo < hi. Contact state is kept once,
/// in the lo→hi orientation, so no sign flips are ever needed.
struct PairKey {
    ParticleId lo;
    ParticleId hi;

    friend constexpr bool operator==(PairKey, PairKey) = default;
    friend constexpr bool operator<(PairKey a, PairKey b) {
        return a.lo != b.lo ? a.lo < b.lo : a.hi < b.hi;
    }
};

}  // namespace dem
