#pragma once
/**
 * A portable, seeded random stream (design.md §4: identical streams across compilers and
 * machines).
 *
 * Engine: std::mt19937_64, whose output sequence for a given seed is fixed by the C++ standard
 * ([rand.predef]: the 10000th output of a default-constructed engine is 9981545732273789042).
 * Every mapping from raw 64-bit words to doubles is our own and uses only +, −, ×, / and
 * sqrt, which IEEE 754 rounds correctly, so the doubles are bitwise identical on every
 * conforming platform (no std::*_distribution, no libm transcendental functions):
 *   uniform()      (word >> 11) · 2^-53, the top 53 bits: a double in [0, 1).
 *   unit_vector()  Marsaglia (1972): (u, v) uniform in the unit disk by rejection from the
 *                  square, s = u² + v², then (2u√(1−s), 2v√(1−s), 1 − 2s) is uniform on S².
 *   disk_point()   rejection from the square [−1, 1)² into the unit disk, scaled.
 *   rotation()     Marsaglia (1972) on S³: (x1, x2) and (x3, x4) uniform in the unit disk,
 *                  s1, s2 their squared norms; q = (x1, x2, x3 √((1−s1)/s2), x4 √((1−s1)/s2))
 *                  is uniform on S³, i.e. a Haar-uniform rotation. This has exactly the
 *                  distribution of the normalised 4-D Gaussian quaternion of physics.md §7.2.
 * Sub-streams: derive_seed(seed, stream) runs the SplitMix64 finaliser (Steele, Lea & Flood
 * 2014, "Fast splittable pseudorandom number generators", OOPSLA) over the seed and the stream
 * id, so that nearby (seed, stream) pairs give unrelated 64-bit engine seeds.
 *
 * [Marsaglia1972] G. Marsaglia, "Choosing a point from the surface of a sphere", Ann. Math.
 *                 Statist. 43, 645 (1972).
 */

#include <cstdint>
#include <random>

#include <Eigen/Core>

#include "engine/core/vec3.hpp"

namespace dem {

/// The SplitMix64 output function applied to `state` advanced by one golden-ratio step:
/// returns the next output and advances `state` [1].
std::uint64_t splitmix64(std::uint64_t& state);

/// A 64-bit engine seed for sub-stream `stream` of master seed `seed`; deterministic and the
/// same on every platform. Distinct (seed, stream) pairs give distinct, unrelated seeds with
/// overwhelming probability [1].
std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream);

/// One random stream. Not thread-safe: give each consumer its own stream (derive_seed).
class RandomStream {
public:
    /// Stream `stream` of master seed `seed` (engine seeded with derive_seed(seed, stream)).
    explicit RandomStream(std::uint64_t seed, std::uint64_t stream = 0);

    /// The next raw 64-bit word of std::mt19937_64 [1].
    std::uint64_t next_u64() { return engine_(); }

    /// Uniform in [0, 1) on the grid k · 2^-53 [1].
    double uniform();

    /// Uniform in [−1, 1) on the grid k · 2^-52 [1].
    double symmetric();

    /// A unit vector uniform on the sphere S² [1].
    Vec3 unit_vector();

    /// A point uniform in the disk of radius `radius` centred on 0 [same unit as radius].
    /// Precondition: radius ≥ 0.
    Eigen::Vector2d disk_point(double radius);

    /// A uniformly random rotation (Haar measure), as a unit quaternion [1].
    Quat rotation();

private:
    std::mt19937_64 engine_;
};

}  // namespace dem
