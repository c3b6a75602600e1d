#include "engine/collision.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "engine/core/errors.hpp"
#include "engine/core/random.hpp"
#include "engine/outcome/fragments.hpp"
#include "engine/setup/bpca.hpp"
#include "engine/simulation.hpp"

namespace dem {
namespace {

/// Steps between checks for the first inter-aggregate contact; t0 is then known to within
/// this many steps (2 ns at 0.1 t_c, against run lengths of microseconds).
constexpr std::int64_t touch_check_every = 50;
/// The fragment history is sampled this many times per planned run length.
constexpr double samples_per_run = 100.0;

/// Calls f(id_a, id_b) for each live contact, in table order. Read from the table in place:
/// Simulation::live_contacts() sorts a copy, which these checks (every 50 steps until the
/// first touch) do not need.
template <class F>
void for_each_live_contact(const Simulation& sim, F&& f) {
    const ContactTable& table = sim.contacts();
    const std::vector<std::uint8_t>& in_contact = table.states().in_contact;
    const std::vector<ParticleId>& id = sim.particles().id;
    for (std::size_t e = 0; e < table.size(); ++e) {
        if (in_contact[e] != 0) f(id[table.lo_index()[e]], id[table.hi_index()[e]]);
    }
}

/// The live contacts as id pairs, for find_fragments (whose result does not depend on the
/// pairs' order or orientation).
std::vector<std::pair<std::uint32_t, std::uint32_t>> contact_pairs(const Simulation& sim) {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
    pairs.reserve(sim.live_contact_count());
    for_each_live_contact(sim, [&](ParticleId a, ParticleId b) { pairs.emplace_back(a, b); });
    return pairs;
}

struct Sample {
    double time;
    std::size_t n_lar;
    std::size_t n_fragments;
};

}  // namespace

void EndRule::validate() const {
    std::vector<std::string> problems;
    auto bad = [&](const char* name, double v, const char* rule) {
        std::ostringstream os;
        os << "end." << name << " = " << v << " is not allowed: " << rule;
        problems.push_back(os.str());
    };
    if (!(std::isfinite(c) && c > 0.0)) bad("c", c, "it must be finite and > 0");
    if (!(std::isfinite(floor) && floor >= 0.0)) bad("floor", floor, "it must be finite and >= 0 s");
    if (!(std::isfinite(extend) && extend > 0.0)) bad("extend", extend, "it must be finite and > 0");
    if (max_extensions < 0) bad("max_extensions", max_extensions, "it must be >= 0");
    if (!(std::isfinite(quiet_fraction) && quiet_fraction > 0.0 && quiet_fraction < 1.0))
        bad("quiet_fraction", quiet_fraction, "it must lie in (0, 1)");
    if (!problems.empty()) {
        std::string msg = "invalid end rule:";
        for (const auto& p : problems) msg += "\n  " + p;
        throw ConfigError(msg);
    }
}

RealizationAggregates realization_aggregates(std::size_t n_tar, std::size_t n_pro,
                                             std::uint64_t seed, std::uint64_t realization,
                                             const MaterialConstants& material) {
    RealizationAggregates a;
    a.target = build_bpca(n_tar, derive_seed(seed, 3 * realization), material).positions;
    a.projectile = build_bpca(n_pro, derive_seed(seed, 3 * realization + 1), material).positions;
    a.rotations = realization_rotations(derive_seed(seed, 3 * realization + 2));
    return a;
}

RealizationAggregates realization_aggregates(const AggregateSource& target,
                                             const AggregateSource& projectile,
                                             std::uint64_t seed, std::uint64_t realization,
                                             const MaterialConstants& material) {
    auto side = [&](const AggregateSource& source, std::uint64_t stream) {
        if (!source.given.empty()) return source.given;
        return build_aggregate(source.kind, source.n, derive_seed(seed, stream), material).positions;
    };
    RealizationAggregates a;
    a.target = side(target, 3 * realization);
    a.projectile = side(projectile, 3 * realization + 1);
    a.rotations = realization_rotations(derive_seed(seed, 3 * realization + 2));
    return a;
}

bool aggregates_touch(const Simulation& sim, std::size_t n_tar) {
    // Ids are the set-up order: target 0 … N_tar−1, then projectile.
    bool touch = false;
    for_each_live_contact(sim, [&](ParticleId a, ParticleId b) {
        touch = touch || (a < n_tar) != (b < n_tar);
    });
    return touch;
}

CollisionResult run_collision(const CollisionConfig& config, const RealizationAggregates& aggregates,
                              CollisionObserver* observer) {
    config.simulation.validate();
    config.end.validate();
    auto interval_ok = [](double interval) { return std::isfinite(interval) && interval >= 0.0; };
    if (config.max_steps < 0 || !interval_ok(config.frame_interval) ||
        !interval_ok(config.thermo_interval) || config.progress_every < 1) {
        std::ostringstream os;
        os << "invalid collision config: max_steps = " << config.max_steps
           << " (must be >= 0), frame_interval = " << config.frame_interval
           << " s (must be finite and >= 0), thermo_interval = " << config.thermo_interval
           << " s (must be finite and >= 0), progress_every = " << config.progress_every
           << " (must be >= 1)";
        throw ConfigError(os.str());
    }
    const MaterialConstants constants = MaterialConstants::from(config.simulation.material);
    CollisionParams params;
    params.v_col = config.v_col;
    params.b_off2 = config.b_off2;
    params.target_rotation = aggregates.rotations.target;
    params.projectile_rotation = aggregates.rotations.projectile;
    CollisionSetup setup = setup_collision(aggregates.target, aggregates.projectile, constants, params);

    const std::size_t n = setup.positions.size();
    const std::size_t n_tar = setup.n_tar;
    const std::vector<std::uint8_t> origin = setup.origin;
    InitialState state;
    state.position = std::move(setup.positions);
    state.velocity = std::move(setup.velocities);
    Simulation sim(config.simulation, std::move(state));

    CollisionResult result;
    result.n_tar = n_tar;
    result.n_pro = setup.n_pro;
    result.b_max = setup.b_max;
    result.threads = sim.threads();
    result.initial = sim.ledger();
    result.e_kin0 = result.initial.kinetic();

    const double dt = sim.time_step();
    const double run_length = std::max(config.end.c * setup.b_max / config.v_col, config.end.floor);  // [s]
    const double miss_deadline = setup.separation / config.v_col + run_length;  // [s]
    const auto sample_every = std::max<std::int64_t>(1, static_cast<std::int64_t>(run_length / samples_per_run / dt));

    bool touched = false;
    double t0 = -1.0;
    double t_end = miss_deadline;
    int extensions = 0;
    std::vector<Sample> samples;
    double next_frame = 0.0;

    std::vector<Vec3> frame_position(n), frame_velocity(n);
    auto emit_frame = [&]() {
        const Fragments f = find_fragments(n, contact_pairs(sim));
        const Particles& p = sim.particles();
        for (std::size_t k = 0; k < n; ++k) {
            frame_position[p.id[k]] = p.position[k];
            frame_velocity[p.id[k]] = p.velocity[k];
        }
        observer->on_frame(Frame{sim.step_count(), sim.time(), frame_position, frame_velocity,
                                 f.label, origin});
    };
    if (observer != nullptr && config.frame_interval > 0.0) {
        emit_frame();
        next_frame = config.frame_interval;
    }

    // Thermo samples: the next is due at k·thermo_interval for the smallest k with
    // k·thermo_interval > t (a product, so no drift accumulates over thousands of samples; an
    // interval below Δt gives one sample per step). last_thermo_step keeps the end from
    // repeating a sample.
    const bool thermo = observer != nullptr && config.thermo_interval > 0.0;
    double next_thermo = 0.0;  // [s]
    std::int64_t last_thermo_step = -1;
    auto emit_thermo = [&]() {
        const Fragments f = find_fragments(n, contact_pairs(sim));
        observer->on_thermo(ThermoSample{sim.step_count(), sim.time(), sim.ledger(),
                                         sim.live_contact_count(), f.largest, f.size.size()});
        last_thermo_step = sim.step_count();
        const double t = sim.time();  // [s]
        const double interval = config.thermo_interval;  // [s]
        next_thermo = (std::floor(t / interval) + 1.0) * interval;
        if (!(next_thermo > t)) next_thermo += interval;  // t / interval was rounded up
        if (!(next_thermo > t)) {  // interval < ulp(t): one sample per step
            next_thermo = std::nextafter(t, std::numeric_limits<double>::infinity());
        }
    };
    if (thermo) emit_thermo();

    for (;;) {
        if (config.max_steps > 0 && sim.step_count() >= config.max_steps) {
            std::ostringstream os;
            os << "step cap: " << config.max_steps << " steps (t = " << sim.time()
               << " s) reached before the end rule (t_end = " << t_end << " s)";
            throw SimulationError(os.str());
        }
        sim.step();
        const std::int64_t k = sim.step_count();
        if (!touched && k % touch_check_every == 0 && aggregates_touch(sim, n_tar)) {
            touched = true;
            t0 = sim.time();
            t_end = t0 + run_length;
        }
        if (k % sample_every == 0) {
            const Fragments f = find_fragments(n, contact_pairs(sim));
            samples.push_back({sim.time(), f.largest, f.size.size()});
        }
        if (observer != nullptr) {
            if (config.frame_interval > 0.0 && sim.time() >= next_frame) {
                emit_frame();
                next_frame += config.frame_interval;
            }
            if (thermo && sim.time() >= next_thermo) emit_thermo();
            if (k % config.progress_every == 0) {
                const Fragments f = find_fragments(n, contact_pairs(sim));
                observer->on_progress(CollisionProgress{k, sim.time(), t_end,
                                                        sim.live_contact_count(), f.largest, touched});
            }
        }
        if (observer != nullptr && observer->should_stop()) {
            result.stopped = true;
            result.steps = sim.step_count();
            result.t_end = sim.time();
            result.t_first_contact = t0;
            return result;
        }
        if (sim.time() < t_end) continue;
        if (!touched) {
            result.end_reason = EndReason::Miss;
            break;
        }
        // Quiet if N_lar and the fragment count did not change in the last part of the run.
        const double quiet_from = t_end - config.end.quiet_fraction * (t_end - t0);
        const Fragments now = find_fragments(n, contact_pairs(sim));
        bool quiet = true;
        for (const Sample& s : samples) {
            if (s.time >= quiet_from && (s.n_lar != now.largest || s.n_fragments != now.size.size())) {
                quiet = false;
            }
        }
        if (quiet) {
            result.end_reason = extensions == 0 ? EndReason::Settled : EndReason::SettledAfterExtension;
            break;
        }
        if (extensions == config.end.max_extensions) {
            result.end_reason = EndReason::ExtensionCap;
            break;
        }
        ++extensions;
        t_end += config.end.extend * (t_end - t0);
    }
    if (observer != nullptr && config.frame_interval > 0.0) emit_frame();
    if (thermo && last_thermo_step != sim.step_count()) emit_thermo();

    const Fragments f = find_fragments(n, contact_pairs(sim));
    result.n_lar = f.largest;
    result.f_gro = growth_efficiency(f.largest, n_tar, result.n_pro);
    result.fragments = f.spectrum;
    result.final = sim.ledger();
    result.energy_error_rel = std::abs(result.final.total() - result.initial.total()) / result.e_kin0;
    result.steps = sim.step_count();
    result.t_end = sim.time();
    result.t_first_contact = t0;
    result.neighbor_rebuilds = sim.neighbor_rebuilds();
    return result;
}

}  // namespace dem
