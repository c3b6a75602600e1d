#include "engine/core/random.hpp"

#include <cmath>

namespace dem {

std::uint64_t splitmix64(std::uint64_t& state) {
    state += 0x9E3779B97F4A7C15ULL;  // 2^64 / golden ratio
    std::uint64_t z = state;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) {
    // Two rounds: the first whitens the master seed, the second mixes in the stream id, so
    // that neither (seed, stream) ↔ (seed + 1, stream − 1) nor small ids collide.
    std::uint64_t state = seed;
    const std::uint64_t whitened = splitmix64(state);
    state = whitened ^ (stream * 0xD1B54A32D192ED03ULL);  // odd multiplier: a bijection
    return splitmix64(state);
}

RandomStream::RandomStream(std::uint64_t seed, std::uint64_t stream)
    : engine_(derive_seed(seed, stream)) {}

double RandomStream::uniform() {
    constexpr double two_to_minus_53 = 0x1.0p-53;
    return static_cast<double>(engine_() >> 11) * two_to_minus_53;
}

double RandomStream::symmetric() {
    constexpr double two_to_minus_52 = 0x1.0p-52;
    // top 53 bits k ∈ [0, 2^53): k · 2^-52 − 1 ∈ [−1, 1), exact in double
    return static_cast<double>(engine_() >> 11) * two_to_minus_52 - 1.0;
}

Vec3 RandomStream::unit_vector() {
    for (;;) {
        const double u = symmetric();
        const double v = symmetric();
        const double s = u * u + v * v;  // squared radius in the unit disk [1]
        if (s >= 1.0) continue;          // acceptance π/4
        const double w = 2.0 * std::sqrt(1.0 - s);
        return Vec3(u * w, v * w, 1.0 - 2.0 * s);
    }
}

Eigen::Vector2d RandomStream::disk_point(double radius) {
    for (;;) {
        const double u = symmetric();
        const double v = symmetric();
        if (u * u + v * v >= 1.0) continue;
        return Eigen::Vector2d(radius * u, radius * v);
    }
}

Quat RandomStream::rotation() {
    double x1, x2, s1;
    do {
        x1 = symmetric();
        x2 = symmetric();
        s1 = x1 * x1 + x2 * x2;
    } while (s1 >= 1.0);
    double x3, x4, s2;
    do {
        x3 = symmetric();
        x4 = symmetric();
        s2 = x3 * x3 + x4 * x4;
    } while (s2 >= 1.0 || s2 == 0.0);
    const double f = std::sqrt((1.0 - s1) / s2);
    const double w = x1, x = x2, y = x3 * f, z = x4 * f;
    // |q| = 1 up to rounding; normalise once more in a fixed order (not Eigen's SIMD sum) so
    // the stream stays bitwise portable. Eigen's constructor order is (w, x, y, z).
    const double norm = std::sqrt(w * w + x * x + y * y + z * z);
    return Quat(w / norm, x / norm, y / norm, z / norm);
}

}  // namespace dem
