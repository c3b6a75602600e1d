#pragma once
/**
 * Simulation: the step loop of one system of monomers (physics.md §5), its contacts and its
 * energy ledger. Deterministic: the same inputs give bitwise-equal results for any thread
 * count and any storage order of the particles (sums run in the fixed order of contact keys
 * and of fixed-size chunks). No I/O, no printing; progress goes to an Observer.
 */

#include <cstdint>
#include <functional>
#include <vector>

#include "engine/config/simulation_config.hpp"
#include "engine/contact/contact_block.hpp"
#include "engine/contact/contact_table.hpp"
#include "engine/contact/material.hpp"
#include "engine/contact/model.hpp"
#include "engine/core/chunk_queue.hpp"
#include "engine/core/particles.hpp"
#include "engine/energy_ledger.hpp"
#include "engine/neighbor/cell_grid.hpp"

namespace dem {

class Simulation;

/// What an observer sees every `progress_every` steps.
struct Progress {
    std::int64_t step = 0;            ///< steps done [1]
    double time = 0.0;                ///< simulated time [s]
    std::size_t live_contacts = 0;    ///< contacts now [1]
    std::int64_t connections = 0;     ///< N_con so far [1]
    std::int64_t disconnections = 0;  ///< N_cut so far [1]
};

/// Receives progress from a running simulation (campaign/ implements it; the engine never
/// prints). `simulation` may be inspected (ledger, particles) but not modified.
class Observer {
public:
    virtual ~Observer() = default;
    virtual void on_progress(const Progress& progress, const Simulation& simulation) = 0;
};

/// Wall time [s] spent in each phase of step() since construction; a profile any run can
/// afford (a few clock reads per step). The phases add up to the step loop's time.
struct StepTimes {
    double integrate = 0.0;        ///< opening kick and drift, per particle [s]
    double neighbor_search = 0.0;  ///< cell-list rebuilds and contact-table merges [s]
    double contacts = 0.0;         ///< per-contact evaluate(): JKR, drag, springs, pointers [s]
    double gather = 0.0;           ///< per-particle force sums and closing kick [s]
    double events = 0.0;           ///< event-consistent kicks, ledger sums, checks [s]
};

/// Initial state of a system: per particle, in storage order. Empty velocity or angular
/// velocity means zero; empty ids means ids 0 … N−1 in storage order.
struct InitialState {
    std::vector<Vec3> position;          ///< [m]
    std::vector<Vec3> velocity;          ///< [m s^-1]
    std::vector<Vec3> angular_velocity;  ///< [rad s^-1]
    std::vector<ParticleId> id;          ///< a permutation of 0 … N−1
};

class Simulation {
public:
    /// Validates config and state (ConfigError naming the problem). Particles are then stored
    /// in an order of the simulation's choosing (spatial locality). Pairs with centre distance
    /// ≤ 2 r1 start in contact, with zero spring displacements; they are not counted in N_con.
    Simulation(const SimulationConfig& config, InitialState state);

    /// One kick–drift–kick step. Throws SimulationError on a non-finite force or position
    /// (naming the step and the particle id) or a broken contact-table invariant.
    void step();

    /// `steps` steps; the observer (if any) is called every `progress_every` steps (≥ 1).
    void run(std::int64_t steps, Observer* observer = nullptr, std::int64_t progress_every = 1000);

    /// Steps until `stop(*this)` returns true (checked every `check_every` steps) or
    /// `max_steps` more steps are done; returns whether `stop` ended the run.
    bool run_until(const std::function<bool(const Simulation&)>& stop, std::int64_t check_every,
                   std::int64_t max_steps, Observer* observer = nullptr,
                   std::int64_t progress_every = 1000);

    /// Stored energies now plus everything dissipated since t = 0 (O(N) to compute).
    EnergyLedger ledger() const;

    /// Live contacts as pairs of ids (lo < hi), sorted.
    std::vector<PairKey> live_contacts() const;
    std::size_t live_contact_count() const { return table_.count_in_contact(); }

    /// Particles in storage order (which the simulation chooses; use id or index_of()).
    const Particles& particles() const { return particles_; }
    /// Storage index of particle `id`.
    std::uint32_t index_of(ParticleId id) const { return index_of_id_[id]; }
    /// The contact table; its keys are storage-index pairs (see particles()).
    const ContactTable& contacts() const { return table_; }
    const MaterialConstants& constants() const { return constants_; }
    const ContactModel& model() const { return model_; }
    const SimulationConfig& config() const { return config_; }
    double time_step() const { return dt_; }            ///< Δt [s]
    double time() const { return time_; }               ///< t [s]
    std::int64_t step_count() const { return steps_; }  ///< steps done [1]
    /// OpenMP threads used: config.threads (or the OpenMP default), at most one per
    /// config.particles_per_thread particles.
    int threads() const { return threads_; }
    std::int64_t neighbor_rebuilds() const { return rebuilds_; }
    const StepTimes& step_times() const { return times_; }
    Progress progress() const;

private:
    void rebuild_neighbors();
    /// Forces and torques of every contact, stored per entry, then each particle's sum; with
    /// kick = true also the closing half kick. dt = 0 for the initial evaluation.
    void compute_forces(double dt, bool rotate_pointers, bool kick);
    /// Normal impulse returning an event's overshoot energy to the pair (i, j) (storage
    /// indices); see SimulationConfig::restore_event_overshoot.
    void restore_overshoot(std::uint32_t i, std::uint32_t j, bool created);

    SimulationConfig config_;
    MaterialConstants constants_;
    ContactModel model_;
    double dt_;
    int threads_;
    double neighbor_cutoff_;  ///< 2 r1 + δ_c + skin [m]
    double half_skin2_;       ///< (skin/2)² [m²]
    double outer_cutoff_;     ///< neighbor_cutoff_ + outer_extra_skins skin [m]
    double outer_half_margin2_;  ///< ((outer_cutoff_ − neighbor_cutoff_)/2)² [m²]

    Particles particles_;
    std::vector<std::uint32_t> index_of_id_;
    std::vector<std::uint32_t> storage_index_;  ///< 0 … N−1: contact keys are storage indices
    std::vector<Vec3> position_at_rebuild_;
    CellGrid grid_;
    std::vector<Candidate> candidates_;
    std::vector<Candidate> outer_candidates_;  ///< pairs within outer_cutoff_ at the outer build
    std::vector<std::uint8_t> outer_kept_;     ///< per outer pair: within the cutoff now (scratch)
    std::vector<Vec3> position_at_outer_;  ///< at the last grid search; empty before it
    ContactTable table_;
    std::vector<Vec3> drag_velocity_;  ///< damped models: v(t + Δt) the drag reads [m s^-1]
    std::vector<Vec3> entry_force_;      ///< per table entry: force on its lo particle [N]
    std::vector<Vec3> entry_torque_lo_;  ///< per entry, frictional models only [N m]
    std::vector<Vec3> entry_torque_hi_;  ///< per entry, frictional models only [N m]
    std::vector<ContactTally> chunk_tally_;
    std::vector<std::int64_t> chunk_bad_entry_;
    std::vector<std::vector<ContactEvent>> chunk_events_;
    ChunkQueue chunk_queue_;  ///< hands the contact chunks to the threads

    ContactTally accumulated_;
    StepTimes times_;
    double time_ = 0.0;
    std::int64_t steps_ = 0;
    std::int64_t steps_since_rebuild_ = 0;
    std::int64_t rebuilds_ = 0;
};

}  // namespace dem
