#pragma once
/**
 * One aggregate–aggregate collision from set-up to outcome (physics.md §7, §8, §10.5–§10.7,
 * §10.11): the driver both `dustdem collide` and the campaign workers call.
 *
 * Realization r of seed S (physics.md §10.5): target = BPCA(N_tar, derive_seed(S, 3r)),
 * projectile = BPCA(N_pro, derive_seed(S, 3r + 1)), rotations =
 * realization_rotations(derive_seed(S, 3r + 2)). `dustdem collide --seed S` is realization 0.
 * Either side may instead be another builder's (AggregateSource::kind) or an aggregate given
 * as positions (read from a file by the caller).
 *
 * End rule (physics.md §10.7): t0 is the time of the first inter-aggregate contact; the run
 * ends at t_end = t0 + max(C b_max/v_col, t_floor), extended by `extend`·(t_end − t0) at most
 * `max_extensions` times while N_lar or the number of fragments changed during the last
 * `quiet_fraction` of the run. No contact by t = max(C b_max/v_col, t_floor) + the time to
 * close the initial gap: a miss.
 */

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "engine/config/simulation_config.hpp"
#include "engine/core/vec3.hpp"
#include "engine/end_reason.hpp"
#include "engine/energy_ledger.hpp"
#include "engine/setup/aggregate_builder.hpp"
#include "engine/setup/collision_setup.hpp"

namespace dem {

class Simulation;

/// The stop rule of physics.md §10.7.
struct EndRule {
    double c = 5.0;              ///< C in t0 + C b_max/v_col [1]
    double floor = 1e-6;         ///< t_floor [s]
    double extend = 0.5;         ///< an extension adds this fraction of (t_end − t0) [1]
    int max_extensions = 2;      ///< at most this many extensions [1]
    double quiet_fraction = 0.2; ///< N_lar and the fragment count must not change in this last
                                 ///< fraction of the run [1]
    void validate() const;       ///< ConfigError naming every bad value
};

struct CollisionConfig {
    SimulationConfig simulation;  ///< material, model, Δt, threads
    double v_col = 10.0;          ///< relative speed [m s^-1]
    double b_off2 = 0.0;          ///< B_off² [1]
    EndRule end;
    /// A run that needs more steps than this fails with SimulationError ("step cap"); 0 = no cap.
    std::int64_t max_steps = 0;
    double frame_interval = 0.0;       ///< time between frames [s]; 0 = no frames
    double thermo_interval = 0.0;      ///< time between thermo samples [s]; 0 = none
    std::int64_t progress_every = 2000;  ///< steps between progress reports [1]
};

/// The two aggregates of a realization, unrotated, and their rotations.
struct RealizationAggregates {
    std::vector<Vec3> target;      ///< [m]
    std::vector<Vec3> projectile;  ///< [m]
    AggregateRotations rotations;
};

/// Builds realization `realization` of `seed` (see the file comment). n_tar, n_pro ≥ 1.
RealizationAggregates realization_aggregates(std::size_t n_tar, std::size_t n_pro,
                                             std::uint64_t seed, std::uint64_t realization,
                                             const MaterialConstants& material);

/// Where one side of a collision comes from: built by `kind` from the realization's seed, or
/// given (an aggregate read from a file: the same positions in every realization, which then
/// differ only in their rotations).
struct AggregateSource {
    AggregateKind kind = AggregateKind::Bpca;  ///< the builder, if `given` is empty
    std::size_t n = 0;                         ///< monomers to build, ≥ 1 [1]
    std::vector<Vec3> given;                   ///< if non-empty: these centres, not built [m]

    /// The number of monomers of this side [1].
    [[nodiscard]] std::size_t size() const { return given.empty() ? n : given.size(); }
};

/// Realization `realization` of `seed` with each side from its source: a built side is
/// build_aggregate(kind, n, derive_seed(seed, 3r)) (target) or derive_seed(seed, 3r + 1)
/// (projectile), so BPCA sources give bitwise the aggregates of the overload above; the
/// rotations are those of the file comment in every case. Throws the builders' ConfigError.
RealizationAggregates realization_aggregates(const AggregateSource& target,
                                             const AggregateSource& projectile,
                                             std::uint64_t seed, std::uint64_t realization,
                                             const MaterialConstants& material);

/// Progress of a running collision.
struct CollisionProgress {
    std::int64_t step = 0;         ///< [1]
    double time = 0.0;             ///< [s]
    double planned_end = 0.0;      ///< current t_end, or the miss deadline before contact [s]
    std::size_t live_contacts = 0; ///< [1]
    std::size_t n_lar = 0;         ///< largest fragment now [1]
    bool touched = false;          ///< first inter-aggregate contact has happened
};

/// A snapshot, every array indexed by particle id (target 0 … N_tar−1, then projectile).
struct Frame {
    std::int64_t step;
    double time;                                ///< [s]
    const std::vector<Vec3>& position;          ///< [m]
    const std::vector<Vec3>& velocity;          ///< [m s^-1]
    const std::vector<std::uint32_t>& fragment; ///< fragment label [1]
    const std::vector<std::uint8_t>& origin;    ///< 0 target, 1 projectile [1]
};

/** One sample of a collision's time series (CollisionConfig::thermo_interval): delivered at
 *  t = 0, at t ≥ k·thermo_interval for k = 1, 2, … (the first step reaching each; one sample
 *  per step at most) and at t_end, never twice for one step. The energies are in the
 *  centre-of-mass frame, as CollisionResult::e_kin0: the set-up puts the CM at rest and the
 *  contact forces, equal and opposite, keep it there. */
struct ThermoSample {
    std::int64_t step = 0;           ///< [1]
    double time = 0.0;               ///< [s]
    /// Kinetic (translational, rotational) and stored energies now, dissipation since t = 0,
    /// N_con and N_cut; ledger.total() is conserved to the run's energy_error_rel·e_kin0 [J].
    EnergyLedger ledger;
    std::size_t live_contacts = 0;   ///< [1]
    std::size_t n_lar = 0;           ///< largest fragment [particles]
    std::size_t fragments = 0;       ///< connected components of the live contacts, all sizes [1]
};

/// Receives progress, frames and thermo samples (cli/ and campaign/ implement it; the engine
/// never prints). Observing only reads: a run's result does not depend on its observer,
/// except that the observer may end the run early (should_stop), and then there is no result.
class CollisionObserver {
public:
    virtual ~CollisionObserver() = default;
    virtual void on_progress(const CollisionProgress&) {}
    virtual void on_frame(const Frame&) {}
    virtual void on_thermo(const ThermoSample&) {}
    /// Asked after every step: true ends the run there, cleanly, with CollisionResult::stopped
    /// set (a campaign giving up a task on a stop signal). Polled per step, not at the
    /// progress calls, so that a stop takes effect within one step; keep it cheap.
    virtual bool should_stop() { return false; }
};

/// The outcome of one collision (design.md §4).
struct CollisionResult {
    double f_gro = 0.0;        ///< (N_lar − N_tar)/N_pro [1]
    std::size_t n_lar = 0;     ///< [1]
    std::size_t n_tar = 0, n_pro = 0;
    std::vector<std::pair<std::size_t, std::size_t>> fragments;  ///< (size, count) ascending
    double e_kin0 = 0.0;       ///< initial kinetic energy, CM frame [J]
    EnergyLedger initial;      ///< at t = 0
    EnergyLedger final;        ///< at t_end
    double energy_error_rel = 0.0;  ///< |E(t_end) + E_dis − E(0)| / e_kin0 [1]
    std::int64_t steps = 0;
    double t_end = 0.0;        ///< [s]
    double t_first_contact = -1.0;  ///< t0 [s]; −1 for a miss
    double b_max = 0.0;        ///< [m]
    EndReason end_reason = EndReason::Settled;  ///< the rule that ended the run (never NotRecorded)
    int threads = 1;
    std::int64_t neighbor_rebuilds = 0;
    /// The observer stopped the run (CollisionObserver::should_stop) at step `steps`, time
    /// `t_end`, before its end rule: every other field is unset and the run is no result.
    bool stopped = false;
};

/// Whether a live contact joins the target (ids 0 … n_tar−1, the set-up order) to the
/// projectile (ids ≥ n_tar): the first touch, which starts the run's clock. Reads the
/// contact table in place, without allocating.
bool aggregates_touch(const Simulation& sim, std::size_t n_tar);

/// Sets up (physics.md §7.2) and runs one collision to its end rule, then analyses it.
/// Throws ConfigError for bad inputs (naming them) and SimulationError for a step cap or an
/// instability.
CollisionResult run_collision(const CollisionConfig& config, const RealizationAggregates& aggregates,
                              CollisionObserver* observer = nullptr);

}  // namespace dem
