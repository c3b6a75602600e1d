#pragma once
/// Particle store: structure of arrays, one entry per monomer, all SI (style.md §5).
/// Storage order is arbitrary; `id` is the stable identity (ids are 0 … N−1, each once).
/// All monomers share one material, so mass, radius and inertia live in MaterialConstants.

#include <cstddef>
#include <vector>

#include "engine/core/ids.hpp"
#include "engine/core/vec3.hpp"

namespace dem {

struct Particles {
    std::vector<ParticleId> id;          ///< stable id [1]
    std::vector<Vec3> position;          ///< x [m]
    std::vector<Vec3> velocity;          ///< v [m s^-1]
    std::vector<Vec3> angular_velocity;  ///< ω [rad s^-1]
    std::vector<Vec3> force;             ///< total force of the last evaluation [N]
    std::vector<Vec3> torque;            ///< total torque of the last evaluation [N m]

    std::size_t size() const { return id.size(); }

    /// Resizes every array to n (new entries zero, ids unset).
    void resize(std::size_t n) {
        id.resize(n);
        position.resize(n, Vec3::Zero());
        velocity.resize(n, Vec3::Zero());
        angular_velocity.resize(n, Vec3::Zero());
        force.resize(n, Vec3::Zero());
        torque.resize(n, Vec3::Zero());
    }
};

}  // namespace dem
