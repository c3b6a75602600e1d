#pragma once
/// Small hand-built clusters for engine tests: random trees with every bond at the
/// equilibrium distance 2 r1 − δ0 (physics.md §6.2) and no other pair closer than 2 r1, and a
/// two-cluster collision built from them. Independent of the BPCA builder on purpose.

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "engine/contact/material.hpp"
#include "engine/simulation.hpp"

namespace dem::test {

/// Uniform double in [0, 1) from the top 53 bits (portable, unlike the std distributions).
inline double uniform01(std::mt19937_64& rng) {
    return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

inline Vec3 random_unit_vector(std::mt19937_64& rng) {
    const double z = 2.0 * uniform01(rng) - 1.0;
    const double phi = 2.0 * 3.14159265358979323846 * uniform01(rng);
    const double s = std::sqrt(1.0 - z * z);
    return {s * std::cos(phi), s * std::sin(phi), z};
}

/// A random tree of n particles, centred on its centre of mass: each new particle bonds to a
/// random earlier one in a random direction, rejected if it would come within 2 r1 of any
/// other particle.
inline std::vector<Vec3> random_tree(std::size_t n, std::uint64_t seed, const MaterialConstants& c) {
    std::mt19937_64 rng(seed);
    const double r1 = c.input.radius;
    const double bond = 2.0 * r1 - c.equilibrium_compression;
    std::vector<Vec3> x{Vec3::Zero()};
    while (x.size() < n) {
        const auto parent = static_cast<std::size_t>(uniform01(rng) * static_cast<double>(x.size()));
        const Vec3 candidate = x[parent] + bond * random_unit_vector(rng);
        bool clear = true;
        for (std::size_t k = 0; k < x.size() && clear; ++k) {
            if (k != parent && (x[k] - candidate).norm() < 2.0 * r1) clear = false;
        }
        if (clear) x.push_back(candidate);
    }
    Vec3 cm = Vec3::Zero();
    for (const Vec3& p : x) cm += p;
    cm /= static_cast<double>(n);
    for (Vec3& p : x) p -= cm;
    return x;
}

/// Two random trees of n particles each approaching along x at relative speed v_col [m/s],
/// offset by `offset` [m] along y, with a gap of 0.5 r1 between their extents along x.
inline InitialState cluster_collision(std::size_t n, double v_col, double offset,
                                      const MaterialConstants& c, std::uint64_t seed = 7) {
    const std::vector<Vec3> a = random_tree(n, seed, c);
    const std::vector<Vec3> b = random_tree(n, seed + 1, c);
    double a_max = -1e300, b_min = 1e300;
    for (const Vec3& p : a) a_max = std::max(a_max, p.x());
    for (const Vec3& p : b) b_min = std::min(b_min, p.x());
    const double shift = a_max - b_min + 2.5 * c.input.radius;
    InitialState s;
    for (const Vec3& p : a) {
        s.position.push_back(p + Vec3(-0.5 * shift, -0.5 * offset, 0));
        s.velocity.emplace_back(0.5 * v_col, 0, 0);
    }
    for (const Vec3& p : b) {
        s.position.push_back(p + Vec3(0.5 * shift, 0.5 * offset, 0));
        s.velocity.emplace_back(-0.5 * v_col, 0, 0);
    }
    return s;
}

inline Vec3 total_momentum(const Simulation& sim) {
    Vec3 p = Vec3::Zero();
    for (const Vec3& v : sim.particles().velocity) p += sim.constants().mass * v;
    return p;
}

/// Σ (x × m v + I ω) about the origin [kg m² s^-1].
inline Vec3 total_angular_momentum(const Simulation& sim) {
    Vec3 l = Vec3::Zero();
    const auto& pt = sim.particles();
    for (std::size_t k = 0; k < pt.size(); ++k) {
        l += pt.position[k].cross(sim.constants().mass * pt.velocity[k]) +
             sim.constants().moment_of_inertia * pt.angular_velocity[k];
    }
    return l;
}

}  // namespace dem::test
