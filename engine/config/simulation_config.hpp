#pragma once
/// The parameters of one simulation run, all SI (style.md §10). Defaults are those of
/// physics.md §10.

#include <cstdint>

#include "engine/contact/material.hpp"
#include "engine/contact/model.hpp"
#include "engine/contact/tangential_modes.hpp"

namespace dem {

struct SimulationConfig {
    Material material = Material::ice();  ///< monomer material (physics.md §1.1)
    /// The tangential springs and their stiffness multipliers (all three at 1: the paper's
    /// frictional model; TangentialModes::from_friction(false): frictionless).
    TangentialModes tangential = TangentialModes::from_friction(true);
    double viscoelastic_time = 0.0;       ///< T_vis [s]; 0 = no viscous drag
    double time_step_tc = 0.1;            ///< Δt / t_c [1] (physics.md §10.3)
    /// Booking of clamp dissipation: PlasticWork (physics.md §10.9) or ExactDrop.
    ClampDissipation clamp_dissipation = ClampDissipation::PlasticWork;
    double skin = 0.2;                    ///< neighbour-list skin / r1 [1]
    /// Contact events are detected at step ends, past their thresholds (δ = 0, δ = −δ_c). If
    /// true, a normal impulse on the pair hands the potential between the threshold and the
    /// detected δ back to the pair's relative motion, so each event books its physical
    /// energy (−U_n(0) at creation, U_n(−δ_c) at breaking, physics.md §2.5) and the dynamics
    /// have no O(Δt) bias from late detection; the ledger closes either way. If false, the
    /// potential at the detected δ is booked (physics.md §10.9 read literally).
    bool restore_event_overshoot = true;
    /// OpenMP threads at most; 0 = the OpenMP default. Small systems use fewer, see below;
    /// results do not depend on the thread count.
    int threads = 0;
    /// At most one thread per this many particles [1] (fork/join overhead dominates below);
    /// 0 = no limit (tests of thread invariance use it on small systems).
    std::int64_t particles_per_thread = 2048;
    /// Rebuild the neighbour list at least every this many steps [1]; 0 = only when some
    /// particle moved more than half the skin (for tests: 1 = every step).
    std::int64_t rebuild_interval = 0;

    /// Throws ConfigError listing every bad value with its name and the allowed range.
    void validate() const;
};

}  // namespace dem
