#include "engine/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <string>

#include <omp.h>

#include "engine/contact/contact_block.hpp"
#include "engine/core/check.hpp"
#include "engine/core/errors.hpp"
#include "engine/core/even_share.hpp"
#include "engine/core/headroom.hpp"

namespace dem {
namespace {

/// Contacts are evaluated, and their ledger increments summed, in chunks: the entries whose
/// lo particle is one of this many consecutive storage indices. The chunks are then summed
/// in order. Chunk boundaries depend on the particle count only, never on the threads or
/// on which candidate pairs the neighbour list holds (a candidate out of contact adds
/// nothing), so neither changes a sum. Small enough to balance two threads well
/// (2048-entry chunks left one thread 15 % more work at N_tot = 20,000).
constexpr std::size_t chunk_particles = 256;

/// Particles per block of the kick–drift loops and the force sums. Larger blocks have fewer
/// entries reaching in from an earlier block (N_tot = 1e5: sums 1.64 s per 1000 steps with
/// 512, 1.47 s with 2048); 2048 is also SimulationConfig::particles_per_thread, so every
/// thread gets a block.
constexpr std::size_t particle_block = 2048;

/// The outer neighbour list reaches this many skins beyond the neighbour cutoff (0.9 r1 at
/// the default skin of 0.2 r1), so it serves the rebuilds until some particle has moved 2.25
/// skins: one grid search per five rebuilds at 100 m/s.
constexpr double outer_extra_skins = 4.5;

/// Where sum_block reads: the table's entry lists and the contact phase's per-entry
/// outputs, 3-vectors as flat doubles.
struct SumInput {
    const std::uint32_t* lo;                ///< ContactTable::lo_index
    const std::uint32_t* hi;                ///< ContactTable::hi_index
    const std::uint32_t* lo_offsets;        ///< ContactTable::lo_offsets
    const std::uint32_t* crossing_offsets;  ///< ContactTable::crossing_offsets (particle_block)
    const std::uint32_t* crossing_entries;  ///< ContactTable::crossing_entries
    const double* force;                    ///< per entry, on lo [N]
    const double* torque_lo;                ///< per entry [N m]
    const double* torque_hi;                ///< per entry [N m]
};

/// The force (and with Torques the torque) on each particle of block b, [p0, p1): for each
/// particle the sum over its entries in entry order, from +0 — force on lo, −force on hi,
/// torque_lo on lo, torque_hi on hi. The entries reaching into the block from an earlier one
/// come first in entry order, then the block's lo range, which holds all its other entries;
/// each is added where it lands, so no particle's entries need a list of their own (a list
/// per particle meant an index load, then a load anywhere, then a mispredicted loop exit).
template <bool Torques>
void sum_block(const SumInput& g, std::size_t b, std::size_t p0, std::size_t p1, double* force,
               double* torque) {
    for (std::size_t k = 3 * p0; k < 3 * p1; ++k) force[k] = 0.0;
    if constexpr (Torques) {
        for (std::size_t k = 3 * p0; k < 3 * p1; ++k) torque[k] = 0.0;
    }
    auto on_hi = [&](std::size_t e) {
        const std::size_t j = 3 * std::size_t{g.hi[e]};
        force[j] -= g.force[3 * e];
        force[j + 1] -= g.force[3 * e + 1];
        force[j + 2] -= g.force[3 * e + 2];
        if constexpr (Torques) {
            torque[j] += g.torque_hi[3 * e];
            torque[j + 1] += g.torque_hi[3 * e + 1];
            torque[j + 2] += g.torque_hi[3 * e + 2];
        }
    };
    for (std::uint32_t k = g.crossing_offsets[b]; k < g.crossing_offsets[b + 1]; ++k) {
        on_hi(g.crossing_entries[k]);
    }
    for (std::size_t e = g.lo_offsets[p0]; e < g.lo_offsets[p1]; ++e) {
        const std::size_t i = 3 * std::size_t{g.lo[e]};
        force[i] += g.force[3 * e];
        force[i + 1] += g.force[3 * e + 1];
        force[i + 2] += g.force[3 * e + 2];
        if constexpr (Torques) {
            torque[i] += g.torque_lo[3 * e];
            torque[i + 1] += g.torque_lo[3 * e + 1];
            torque[i + 2] += g.torque_lo[3 * e + 2];
        }
        if (g.hi[e] < p1) on_hi(e);
    }
}

/// An array of 3-vectors as its 3N doubles (Vec3 is three packed doubles); nullptr if empty.
static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 arrays are read as flat doubles");
double* flat(std::vector<Vec3>& v) { return v.empty() ? nullptr : v.front().data(); }

/// |x_p − x0_p|², the squared move of particle p since x0 was taken, 3-vectors as flat
/// doubles [m²].
inline double squared_move(const double* x, const double* x0, std::size_t p) {
    const double dx = x[3 * p] - x0[3 * p];
    const double dy = x[3 * p + 1] - x0[3 * p + 1];
    const double dz = x[3 * p + 2] - x0[3 * p + 2];
    return (dx * dx + dy * dy) + dz * dz;
}

/// The half kick u += c a of particles [p0, p1), 3-vectors as flat doubles.
void kick_block(double* u, const double* a, double c, std::size_t p0, std::size_t p1) {
#pragma omp simd
    for (std::size_t k = 3 * p0; k < 3 * p1; ++k) u[k] += c * a[k];
}

bool finite(const Vec3& v) { return v.allFinite(); }

void validate_state(const InitialState& s) {
    const std::size_t n = s.position.size();
    std::vector<std::string> problems;
    if (n == 0) problems.emplace_back("position: at least one particle is needed");
    if (!s.velocity.empty() && s.velocity.size() != n)
        problems.push_back("velocity: " + std::to_string(s.velocity.size()) + " entries for " +
                           std::to_string(n) + " particles");
    if (!s.angular_velocity.empty() && s.angular_velocity.size() != n)
        problems.push_back("angular_velocity: " + std::to_string(s.angular_velocity.size()) +
                           " entries for " + std::to_string(n) + " particles");
    if (!s.id.empty()) {
        if (s.id.size() != n) {
            problems.push_back("id: " + std::to_string(s.id.size()) + " entries for " +
                               std::to_string(n) + " particles");
        } else {
            std::vector<bool> seen(n, false);
            for (const ParticleId i : s.id) {
                if (i >= n || seen[i]) {
                    problems.push_back("id: " + std::to_string(i) +
                                       " is out of range or repeated; ids must be a "
                                       "permutation of 0 … N−1");
                    break;
                }
                seen[i] = true;
            }
        }
    }
    auto check_finite = [&](const std::vector<Vec3>& v, const char* name) {
        for (std::size_t k = 0; k < v.size(); ++k) {
            if (!finite(v[k])) {
                problems.push_back(std::string(name) + "[" + std::to_string(k) +
                                   "] is not finite");
                return;
            }
        }
    };
    check_finite(s.position, "position");
    check_finite(s.velocity, "velocity");
    check_finite(s.angular_velocity, "angular_velocity");
    if (!problems.empty()) {
        std::string msg = "invalid initial state:";
        for (const auto& p : problems) msg += "\n  " + p;
        throw ConfigError(msg);
    }
}

/// Storage order by the Morton code of each particle's cell (edge `cell` [m]), ties by id
/// (`id` empty: ids are the input indices).
std::vector<std::size_t> morton_order(const std::vector<Vec3>& x, const std::vector<ParticleId>& id,
                                      double cell) {
    Vec3 lo = x[0];
    for (const Vec3& p : x) lo = lo.cwiseMin(p);
    auto spread = [](std::uint64_t v) {  // 21 bits → every third bit of 63
        v &= 0x1fffffULL;
        v = (v | v << 32) & 0x1f00000000ffffULL;
        v = (v | v << 16) & 0x1f0000ff0000ffULL;
        v = (v | v << 8) & 0x100f00f00f00f00fULL;
        v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
        v = (v | v << 2) & 0x1249249249249249ULL;
        return v;
    };
    std::vector<std::pair<std::uint64_t, std::size_t>> keyed(x.size());
    for (std::size_t k = 0; k < x.size(); ++k) {
        const Vec3 c = ((x[k] - lo) / cell).cwiseMin(2097151.0);
        keyed[k] = {spread(static_cast<std::uint64_t>(c.x())) |
                        spread(static_cast<std::uint64_t>(c.y())) << 1 |
                        spread(static_cast<std::uint64_t>(c.z())) << 2,
                    k};
    }
    // Ties by id, so the order depends on the particles, not on the order they came in.
    auto id_of = [&](std::size_t k) { return id.empty() ? static_cast<ParticleId>(k) : id[k]; };
    std::sort(keyed.begin(), keyed.end(), [&](const auto& a, const auto& b) {
        return a.first != b.first ? a.first < b.first : id_of(a.second) < id_of(b.second);
    });
    std::vector<std::size_t> order(x.size());
    for (std::size_t k = 0; k < x.size(); ++k) order[k] = keyed[k].second;
    return order;
}

}  // namespace

Simulation::Simulation(const SimulationConfig& config, InitialState state)
    : config_(config),
      constants_((config.validate(), MaterialConstants::from(config.material))),
      model_(ContactModel::make(constants_, config.tangential, config.viscoelastic_time,
                                config.clamp_dissipation)),
      dt_(config.time_step_tc * constants_.time_unit),
      threads_(config.threads > 0 ? config.threads : omp_get_max_threads()) {
    // Fork/join costs more than the work below a few thousand particles per thread; the
    // thread count never changes results, so small systems use fewer threads.
    if (config.particles_per_thread > 0) {
        const auto useful = static_cast<int>(state.position.size() / config.particles_per_thread);
        threads_ = std::max(1, std::min(threads_, useful));
    }
    validate_state(state);
    const std::size_t n = state.position.size();
    const double r1 = constants_.input.radius;
    const double skin = config.skin * r1;
    neighbor_cutoff_ = 2.0 * r1 + constants_.critical_compression + skin;
    half_skin2_ = 0.25 * skin * skin;
    outer_cutoff_ = neighbor_cutoff_ + outer_extra_skins * skin;
    const double outer_margin = outer_cutoff_ - neighbor_cutoff_;  // [m]
    outer_half_margin2_ = 0.25 * outer_margin * outer_margin;

    // Store particles in Morton (Z-curve) order of their cells, ties by id: contact partners
    // sit close in memory, and the order is canonical (the same whatever order the particles
    // came in), so contacts can be keyed and summed by storage index and stay independent of
    // the input order (tests/physics/test_invariance).
    const std::vector<std::size_t> order = morton_order(state.position, state.id, 2.0 * r1);
    particles_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
        const std::size_t from = order[k];
        particles_.position[k] = state.position[from];
        if (!state.velocity.empty()) particles_.velocity[k] = state.velocity[from];
        if (!state.angular_velocity.empty()) particles_.angular_velocity[k] = state.angular_velocity[from];
        particles_.id[k] = state.id.empty() ? static_cast<ParticleId>(from) : state.id[from];
    }
    index_of_id_.resize(n);
    for (std::size_t k = 0; k < n; ++k) index_of_id_[particles_.id[k]] = static_cast<std::uint32_t>(k);
    storage_index_.resize(n);
    for (std::size_t k = 0; k < n; ++k) storage_index_[k] = static_cast<std::uint32_t>(k);
    if (model_.damping.has_value()) drag_velocity_.resize(n);

    // Without tangential springs the contact phase reads only the normal history; the table
    // then neither stores nor copies the other nine fields (at a rebuild, most of its time).
    table_.keep_tangential_history(!model_.is_frictionless());
    rebuild_neighbors();
    // Initial contacts: every pair within 2 r1, with zero spring displacements.
    for (std::size_t e = 0; e < table_.size(); ++e) {
        const Vec3 sep = particles_.position[table_.lo_index()[e]] - particles_.position[table_.hi_index()[e]];
        if (sep.norm() <= 2.0 * r1) {
            const Vec3 n_c = sep.normalized();
            ContactState s = table_.state(e);
            s.in_contact = true;
            s.pointer_lo = -n_c;
            s.pointer_hi = n_c;
            s.normal = n_c;
            s.twist = 0.0;
            table_.set_state(e, s);
        }
    }
    compute_forces(0.0, false, false);
}

void Simulation::rebuild_neighbors() {
    // Keys are storage-index pairs: contacts of one region of space are then neighbours in
    // the table, which keeps each thread's particles in its own cache.
    // Two levels: the cell grid finds the pairs within the outer cutoff, and each rebuild
    // keeps those of them within the neighbour cutoff. A pair missing from the outer list
    // was at least outer_cutoff_ apart at its build; it is closer than neighbor_cutoff_ now
    // only if one of its particles has moved more than half the difference since, so while
    // none has, the kept pairs are exactly those the grid would find now.
    const std::size_t n = particles_.size();
    bool outer_valid = !position_at_outer_.empty();  // empty until the first grid search
    if (outer_valid) {
        const double* const x = flat(particles_.position);
        const double* const x0 = flat(position_at_outer_);
        double max_move2 = 0.0;  // [m²]
#pragma omp parallel for simd num_threads(threads_) schedule(static) reduction(max : max_move2)
        for (std::size_t p = 0; p < n; ++p) max_move2 = std::max(max_move2, squared_move(x, x0, p));
        outer_valid = max_move2 <= outer_half_margin2_;
    }
    if (!outer_valid) {
        grid_.find_pairs(particles_.position, storage_index_, storage_index_, outer_cutoff_,
                         threads_, outer_candidates_);
        position_at_outer_ = particles_.position;
    }
    // The grid's own test: a pair is kept unless its squared distance is >= cutoff². Each
    // thread tests a contiguous share of the outer list, then writes its kept pairs after
    // those of the shares before it, so the list keeps its order. Every pair is written and
    // the position advanced by the test, without a branch (a third or so are kept, in no
    // pattern a predictor could learn).
    const double cutoff2 = neighbor_cutoff_ * neighbor_cutoff_;  // [m²]
    const std::size_t n_outer = outer_candidates_.size();
    resize_with_headroom(candidates_, n_outer);
    resize_with_headroom(outer_kept_, n_outer);
    std::vector<std::size_t> share_kept(static_cast<std::size_t>(threads_) + 1, 0);
    const Vec3* const x = particles_.position.data();
#pragma omp parallel num_threads(threads_)
    {
        const auto t = static_cast<std::size_t>(omp_get_thread_num());
        const auto n_shares = static_cast<std::size_t>(omp_get_num_threads());
        const auto [begin, end] = even_share(n_outer, t, n_shares);
        std::size_t kept = 0;
        for (std::size_t k = begin; k < end; ++k) {
            const Candidate& c = outer_candidates_[k];
            const bool keep = (x[c.lo_index] - x[c.hi_index]).squaredNorm() < cutoff2;
            outer_kept_[k] = keep ? 1 : 0;
            kept += keep;
        }
        share_kept[t + 1] = kept;
#pragma omp barrier
        std::size_t at = 0;  // the kept pairs of the shares before this one
        for (std::size_t u = 0; u <= t; ++u) at += share_kept[u];
        // Past this share's last kept pair, a pair not kept goes to a scratch slot: the next
        // slot of the list is the next share's.
        const std::size_t stop = at + kept;
        Candidate scratch;
        for (std::size_t k = begin; k < end; ++k) {
            *(at < stop ? &candidates_[at] : &scratch) = outer_candidates_[k];
            at += outer_kept_[k];
        }
    }
    std::size_t kept = 0;
    for (const std::size_t k : share_kept) kept += k;
    candidates_.resize(kept);
    table_.rebuild(candidates_, particles_.size(), particle_block, threads_);
    resize_with_headroom(entry_force_, table_.size());
    resize_with_headroom(entry_torque_lo_, model_.is_frictionless() ? 0 : table_.size());
    resize_with_headroom(entry_torque_hi_, model_.is_frictionless() ? 0 : table_.size());
    const std::size_t n_chunks = (particles_.size() + chunk_particles - 1) / chunk_particles;
    chunk_tally_.resize(n_chunks);
    chunk_bad_entry_.resize(n_chunks);
    chunk_events_.resize(n_chunks);
    position_at_rebuild_ = particles_.position;
    steps_since_rebuild_ = 0;
    ++rebuilds_;
}

void Simulation::compute_forces(double dt, bool rotate_pointers, bool kick) {
    const std::size_t n_chunks = chunk_tally_.size();
    const std::size_t n_particles = particles_.size();
    const auto& lo_offsets = table_.lo_offsets();
    const auto& lo = table_.lo_index();
    const auto& hi = table_.hi_index();
    auto& states = table_.states();
    const bool frictionless = model_.is_frictionless();
    const auto& x = particles_.position;
    const auto& v = particles_.velocity;
    const auto& w = particles_.angular_velocity;
    // In a step of a damped model the drag reads v(t + Δt) as step() predicted it; the
    // initial evaluation reads v(0).
    const bool predicted = model_.damping.has_value() && kick;
    const Vec3* const drag_velocity = predicted ? drag_velocity_.data() : v.data();
    const double h_over_m = 0.5 * dt / constants_.mass;              // ½Δt/m1 [s kg^-1]
    const double h_over_i = 0.5 * dt / constants_.moment_of_inertia;  // ½Δt/I1 [s kg^-1 m^-2]

    const double t_start = omp_get_wtime();
    double t_contacts_done = t_start;
    const ContactPhaseInput input{x.data(), drag_velocity, w.data(), lo.data(), hi.data(),
                                  dt, rotate_pointers};
    chunk_queue_.reset(n_chunks, threads_);
#pragma omp parallel num_threads(threads_)
    {
        // Each chunk writes only its own entries and its own tally, events and bad entry, so
        // which thread takes it changes nothing.
        while (const std::optional<std::size_t> next = chunk_queue_.take(omp_get_thread_num())) {
            const std::size_t c = *next;
            ContactTally tally;
            std::int64_t bad = -1;
            std::vector<ContactEvent>& events = chunk_events_[c];
            events.clear();
            const ContactPhaseOutput output{
                entry_force_.data(), frictionless ? nullptr : entry_torque_lo_.data(),
                frictionless ? nullptr : entry_torque_hi_.data(), &events, &tally, &bad};
            const std::size_t begin = lo_offsets[c * chunk_particles];
            const std::size_t end = lo_offsets[std::min(n_particles, (c + 1) * chunk_particles)];
            evaluate_contacts(model_, states, begin, end, input, output);
            chunk_tally_[c] = tally;
            chunk_bad_entry_[c] = bad;
        }

#pragma omp barrier
        // Every thread has finished its contacts.
#pragma omp master
        t_contacts_done = omp_get_wtime();
        // Sum each particle's entries in entry order, then kick, block by block of
        // particles, on the flat doubles of the arrays.
        const SumInput g{lo.data(),
                         hi.data(),
                         lo_offsets.data(),
                         table_.crossing_offsets().data(),
                         table_.crossing_entries().data(),
                         flat(entry_force_),
                         frictionless ? nullptr : flat(entry_torque_lo_),
                         frictionless ? nullptr : flat(entry_torque_hi_)};
        double* const f = flat(particles_.force);
        double* const m = flat(particles_.torque);
        double* const v = flat(particles_.velocity);
        double* const w = flat(particles_.angular_velocity);
        const std::size_t n_blocks = (n_particles + particle_block - 1) / particle_block;
#pragma omp for schedule(static)
        for (std::size_t b = 0; b < n_blocks; ++b) {
            const std::size_t p0 = b * particle_block;
            const std::size_t p1 = std::min(n_particles, p0 + particle_block);
            if (frictionless) {
                sum_block<false>(g, b, p0, p1, f, nullptr);
            } else {
                sum_block<true>(g, b, p0, p1, f, m);
                if (kick) kick_block(w, m, h_over_i, p0, p1);
            }
            if (kick) kick_block(v, f, h_over_m, p0, p1);
        }
    }

    const double t_gathered = omp_get_wtime();
    for (std::size_t c = 0; c < n_chunks; ++c) {
        if (chunk_bad_entry_[c] >= 0) {
            const auto e = static_cast<std::size_t>(chunk_bad_entry_[c]);
            std::ostringstream os;
            os << "non-finite contact force at step " << steps_ << " (t = " << time_
               << " s) between particles " << particles_.id[table_.keys()[e].lo] << " and "
               << particles_.id[table_.keys()[e].hi];
            throw SimulationError(os.str());
        }
    }
    if (dt > 0.0) {
        for (std::size_t c = 0; c < n_chunks; ++c) accumulated_ += chunk_tally_[c];
    }
    if (kick) {
        // Event-consistent closing kick (see evaluate() in engine/contact/model.hpp), applied in
        // entry order so the result is independent of the thread count.
        for (std::size_t c = 0; c < n_chunks; ++c) {
            for (const ContactEvent& ev : chunk_events_[c]) {
                const double sign = ev.created ? -1.0 : 1.0;
                const std::uint32_t i = lo[ev.entry];
                const std::uint32_t j = hi[ev.entry];
                particles_.velocity[i] += (sign * h_over_m) * ev.forces.force_lo;
                particles_.velocity[j] -= (sign * h_over_m) * ev.forces.force_lo;
                if (!frictionless) {
                    particles_.angular_velocity[i] += (sign * h_over_i) * ev.forces.torque_lo;
                    particles_.angular_velocity[j] += (sign * h_over_i) * ev.forces.torque_hi;
                }
                if (config_.restore_event_overshoot) restore_overshoot(i, j, ev.created);
            }
        }
    }
    times_.contacts += t_contacts_done - t_start;
    times_.gather += t_gathered - t_contacts_done;
    times_.events += omp_get_wtime() - t_gathered;
}

void Simulation::restore_overshoot(std::uint32_t i, std::uint32_t j, bool created) {
    // The event was detected at δ past its threshold (0 or −δ_c); the ledger booked the
    // potential there. Hand the potential between the threshold and δ back to the pair's
    // normal relative motion, so the event books its physical value (−U_n(0) at creation,
    // U_n(−δ_c) at breaking) and the ledger still closes.
    const NormalJkr& jkr = model_.normal;
    const Vec3 sep = particles_.position[i] - particles_.position[j];
    const double d = sep.norm();
    const Vec3 n_c = sep / d;
    const double delta = 2.0 * jkr.radius - d;  // [m]
    const double energy =                        // ΔK [J]
        created ? jkr.potential(jkr.sqrt_contact_ratio_at(0.0)) -
                      jkr.potential(jkr.sqrt_contact_ratio_at(delta))
                : jkr.breaking_force() * (delta + jkr.critical_compression);
    const double mu = 0.5 * constants_.mass;  // reduced mass [kg]
    const double w = (particles_.velocity[i] - particles_.velocity[j]).dot(n_c);  // [m s^-1]
    const double w2 = w * w + 2.0 * energy / mu;
    if (w2 < 0.0) return;  // not enough normal motion to take it from: keep the booking
    const double w_new = std::copysign(std::sqrt(w2), w);
    const Vec3 dv = (0.5 * (w_new - w)) * n_c;  // equal and opposite: momentum conserved
    particles_.velocity[i] += dv;
    particles_.velocity[j] -= dv;
    accumulated_.dissipated[EnergyChannel::Connection] -= energy;
}

void Simulation::step() {
    const double t_start = omp_get_wtime();
    const double dt = dt_;
    const double h_over_m = 0.5 * dt / constants_.mass;
    const double h_over_i = 0.5 * dt / constants_.moment_of_inertia;
    const bool frictionless = model_.is_frictionless();
    const std::size_t n = particles_.size();
    double max_move2 = 0.0;
    std::size_t first_bad = n;

    // Plain loops over the 3N doubles of each Vec3 array, in blocks of particles, so the
    // kick and drift vectorise; every component gets the operations Vec3 arithmetic gave it.
    double* const x = flat(particles_.position);
    double* const v = flat(particles_.velocity);
    double* const w = flat(particles_.angular_velocity);
    const double* const f = flat(particles_.force);
    const double* const m = flat(particles_.torque);
    const double* const x0 = flat(position_at_rebuild_);
    double* const u = model_.damping.has_value() ? flat(drag_velocity_) : nullptr;
    const std::size_t n_blocks = (n + particle_block - 1) / particle_block;
#pragma omp parallel for schedule(static) num_threads(threads_) \
    reduction(max : max_move2) reduction(min : first_bad)
    for (std::size_t b = 0; b < n_blocks; ++b) {
        const std::size_t p0 = b * particle_block;
        const std::size_t p1 = std::min(n, p0 + particle_block);
        if (u != nullptr) {
            // The drag's v(t + Δt) ≈ v(t + Δt/2) + ½Δt F(t)/m1, second order (physics.md
            // §4): once per particle here, where each pair would form it twice; in the kick's
            // own loop (a second pass over the block cost the drift 7–30 % at N_tot = 1e5).
#pragma omp simd
            for (std::size_t k = 3 * p0; k < 3 * p1; ++k) {
                v[k] += h_over_m * f[k];
                x[k] += dt * v[k];
                u[k] = v[k] + h_over_m * f[k];
            }
        } else {
#pragma omp simd
            for (std::size_t k = 3 * p0; k < 3 * p1; ++k) {
                v[k] += h_over_m * f[k];
                x[k] += dt * v[k];
            }
        }
        if (!frictionless) kick_block(w, m, h_over_i, p0, p1);
        double block_move2 = 0.0;
        double block_finite = 0.0;  // x − x: 0 for finite x, NaN otherwise
#pragma omp simd reduction(max : block_move2) reduction(+ : block_finite)
        for (std::size_t p = p0; p < p1; ++p) {
            block_move2 = std::max(block_move2, squared_move(x, x0, p));
            const double sum = (x[3 * p] + x[3 * p + 1]) + x[3 * p + 2];
            block_finite += sum - sum;
        }
        max_move2 = std::max(max_move2, block_move2);
        if (!(block_finite == 0.0)) {
            for (std::size_t p = p0; p < p1; ++p) {
                if (!finite(particles_.position[p])) {
                    first_bad = std::min(first_bad, p);
                    break;
                }
            }
        }
    }
    if (first_bad < n) {
        std::ostringstream os;
        os << "non-finite position at step " << steps_ + 1 << " of particle "
           << particles_.id[first_bad];
        throw SimulationError(os.str());
    }

    const double t_drifted = omp_get_wtime();
    times_.integrate += t_drifted - t_start;
    ++steps_since_rebuild_;
    if (max_move2 > half_skin2_ ||
        (config_.rebuild_interval > 0 && steps_since_rebuild_ >= config_.rebuild_interval)) {
        rebuild_neighbors();
        times_.neighbor_search += omp_get_wtime() - t_drifted;
    }
    compute_forces(dt, !frictionless, true);
    ++steps_;
    time_ = static_cast<double>(steps_) * dt;
}

Progress Simulation::progress() const {
    return Progress{steps_, time_, table_.count_in_contact(), accumulated_.connections,
                    accumulated_.disconnections};
}

void Simulation::run(std::int64_t steps, Observer* observer, std::int64_t progress_every) {
    DEM_CHECK(progress_every >= 1, "progress_every must be >= 1");
    for (std::int64_t k = 1; k <= steps; ++k) {
        step();
        if (observer != nullptr && k % progress_every == 0) observer->on_progress(progress(), *this);
    }
}

bool Simulation::run_until(const std::function<bool(const Simulation&)>& stop,
                           std::int64_t check_every, std::int64_t max_steps, Observer* observer,
                           std::int64_t progress_every) {
    DEM_CHECK(check_every >= 1 && progress_every >= 1, "check_every and progress_every must be >= 1");
    for (std::int64_t k = 1; k <= max_steps; ++k) {
        step();
        if (observer != nullptr && k % progress_every == 0) observer->on_progress(progress(), *this);
        if (k % check_every == 0 && stop(*this)) return true;
    }
    return false;
}

EnergyLedger Simulation::ledger() const {
    EnergyLedger l;
    const double m = constants_.mass;
    const double inertia = constants_.moment_of_inertia;
    for (std::size_t p = 0; p < particles_.size(); ++p) {
        l.kinetic_translational += 0.5 * m * particles_.velocity[p].squaredNorm();
        l.kinetic_rotational += 0.5 * inertia * particles_.angular_velocity[p].squaredNorm();
    }
    const auto& in_contact = table_.states().in_contact;
    for (std::size_t e = 0; e < table_.size(); ++e) {
        if (in_contact[e] == 0) continue;
        const Vec3 sep = particles_.position[table_.lo_index()[e]] - particles_.position[table_.hi_index()[e]];
        l.potential += potential(model_, sep, table_.state(e));
    }
    l.dissipated = accumulated_.dissipated;
    l.connections = accumulated_.connections;
    l.disconnections = accumulated_.disconnections;
    return l;
}

std::vector<PairKey> Simulation::live_contacts() const {
    std::vector<PairKey> out;
    const auto& in_contact = table_.states().in_contact;
    for (std::size_t e = 0; e < table_.size(); ++e) {
        if (in_contact[e] == 0) continue;
        const ParticleId a = particles_.id[table_.keys()[e].lo];
        const ParticleId b = particles_.id[table_.keys()[e].hi];
        out.push_back(a < b ? PairKey{a, b} : PairKey{b, a});
    }
    std::sort(out.begin(), out.end());
    return out;
}

}  // namespace dem
