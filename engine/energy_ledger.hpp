#pragma once
/// The energy ledger of a run (physics.md §3.5, §8.6): stored energies at one instant and
/// dissipated energies accumulated since t = 0, all in J; contact event counters.
///
/// Identity (physics.md §3.5): total() = E_kin + ΣU + ΣE_dis is conserved up to the
/// integrator's error.

#include <cstdint>

namespace dem {

struct EnergyLedger {
    double kinetic_translational = 0.0;  ///< Σ ½ m1 v² [J]
    double kinetic_rotational = 0.0;     ///< Σ ½ I1 ω² [J]
    double potential_normal = 0.0;       ///< Σ U_n [J]
    double potential_rolling = 0.0;      ///< Σ U_r [J]
    double potential_sliding = 0.0;      ///< Σ U_s [J]
    double potential_twisting = 0.0;     ///< Σ U_t [J]
    double dissipated_connection = 0.0;  ///< E_dis,c [J]
    double dissipated_viscous = 0.0;     ///< E_dis,v [J]
    double dissipated_rolling = 0.0;     ///< E_dis,r [J]
    double dissipated_sliding = 0.0;     ///< E_dis,s [J]
    double dissipated_twisting = 0.0;    ///< E_dis,t [J]
    std::int64_t connections = 0;        ///< N_con: contacts created since t = 0 [1]
    std::int64_t disconnections = 0;     ///< N_cut: contacts broken since t = 0 [1]

    double kinetic() const { return kinetic_translational + kinetic_rotational; }
    double potential() const {
        return potential_normal + potential_rolling + potential_sliding + potential_twisting;
    }
    double dissipated() const {
        return dissipated_connection + dissipated_viscous + dissipated_rolling +
               dissipated_sliding + dissipated_twisting;
    }
    /// E_kin + ΣU + ΣE_dis [J]: constant up to the integration error.
    double total() const { return kinetic() + potential() + dissipated(); }
};

}  // namespace dem
