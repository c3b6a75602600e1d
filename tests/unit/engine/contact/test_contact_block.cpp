// evaluate_contacts() of engine/contact/contact_block.hpp, the vectorised contact phase,
// against evaluate_contacts_one_by_one(), which runs evaluate() per entry: bitwise equal
// histories, per-entry forces and torques, events, ledger and bad-entry index for every
// model, on entry sets that mix every lane kind a block can hold (out of range, created,
// breaking, live, clamping in each mode, Newton's closed-form fallback) and run counts that
// leave partial blocks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "engine/contact/contact_block.hpp"

namespace dem {
namespace {

const MaterialConstants ice = MaterialConstants::from(Material::ice());
const double r1 = ice.input.radius;                 // [m]
const double delta0 = ice.equilibrium_compression;  // [m]
const double delta_c = ice.critical_compression;    // [m]
const double dt = 0.1 * ice.time_unit;              // [s]

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(const Vec3& a, const Vec3& b) {
    return same_bits(a.x(), b.x()) && same_bits(a.y(), b.y()) && same_bits(a.z(), b.z());
}

/// Pairs (2k, 2k+1) of particles, one entry each, with the kinds of contact below.
struct Scene {
    std::vector<Vec3> x, v, w;
    std::vector<std::uint32_t> lo, hi;
    ContactArrays states;
};

/// A unit vector near `axis`, tilted by about `tilt` [rad] in a random direction.
Vec3 tilted(const Vec3& axis, double tilt, std::mt19937_64& rng) {
    std::normal_distribution<double> g(0.0, 1.0);
    const Vec3 r(g(rng), g(rng), g(rng));
    return (axis + tilt * (r - r.dot(axis) * axis).normalized()).normalized();
}

Scene make_scene(std::size_t entries, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::normal_distribution<double> g(0.0, 1.0);
    Scene s;
    s.states.resize(entries);
    for (std::size_t e = 0; e < entries; ++e) {
        const Vec3 n_c = Vec3(g(rng), g(rng), g(rng)).normalized();  // hi → lo
        const int kind = static_cast<int>(e % 9);
        double delta = 0.0;  // compression [m]
        ContactState st;
        st.in_contact = true;
        st.contact_ratio_sqrt = 1.0;
        st.normal = tilted(n_c, 1e-4, rng);
        double tilt = 1e-4;   // pointer tilt from ∓n_c [rad]: within every clamp
        double twist = 0.0;   // [rad]
        switch (kind) {
            case 0: delta = -0.5 * r1; st.in_contact = false; break;             // out of range
            case 1: delta = 0.05 * delta0; st.in_contact = false; break;         // created
            case 2: delta = -1.02 * delta_c; break;                              // breaking
            case 3: delta = -0.80 * delta0; break;                               // q < q_min
            case 4: delta = (0.2 + 1.5 * u(rng)) * delta0; break;                // live
            case 5: delta = delta0; tilt = 0.2; break;                           // slides, rolls
            case 6: delta = 0.5 * delta0; twist = 0.9 / (16.0 * M_PI); break;    // near φ_crit
            case 7: delta = 0.5 * delta0; twist = -1.5 / (16.0 * M_PI); break;   // twists
            default: delta = (u(rng) - 0.5) * delta0; st.contact_ratio_sqrt = 0.9; break;
        }
        st.pointer_lo = tilted(-n_c, tilt, rng);
        st.pointer_hi = tilted(n_c, tilt, rng);
        st.twist = twist;
        if (!st.in_contact) st = ContactState{};
        s.states.set(e, st);
        const Vec3 x_hi(g(rng) * 1e-6, g(rng) * 1e-6, g(rng) * 1e-6);
        s.x.push_back(x_hi + (2.0 * r1 - delta) * n_c);  // lo
        s.x.push_back(x_hi);                             // hi
        for (int k = 0; k < 2; ++k) {
            s.v.push_back(Vec3(g(rng), g(rng), g(rng)));
            s.w.push_back(Vec3(g(rng), g(rng), g(rng)) * 1e7);
        }
        s.lo.push_back(static_cast<std::uint32_t>(2 * e));
        s.hi.push_back(static_cast<std::uint32_t>(2 * e + 1));
    }
    return s;
}

struct Outcome {
    ContactArrays states;
    std::vector<Vec3> force, torque_lo, torque_hi;
    std::vector<ContactEvent> events;
    ContactTally tally;
    std::int64_t bad = -1;
};

Outcome run(const ContactModel& m, Scene s, bool blocks) {
    Outcome o;
    const std::size_t n = s.lo.size();
    const Vec3 nan = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
    o.force.assign(n, nan);
    o.torque_lo.assign(n, nan);
    o.torque_hi.assign(n, nan);
    const ContactPhaseInput in{s.x.data(), s.v.data(), s.w.data(), s.lo.data(), s.hi.data(), dt,
                               !m.is_frictionless()};
    const bool frictionless = m.is_frictionless();
    const ContactPhaseOutput out{o.force.data(), frictionless ? nullptr : o.torque_lo.data(),
                                 frictionless ? nullptr : o.torque_hi.data(), &o.events, &o.tally,
                                 &o.bad};
    // Two runs of the table, split off the block grid, as a chunk boundary splits it.
    const std::size_t split = n / 3;
    if (blocks) {
        evaluate_contacts(m, s.states, 0, split, in, out);
        evaluate_contacts(m, s.states, split, n, in, out);
    } else {
        evaluate_contacts_one_by_one(m, s.states, 0, split, in, out);
        evaluate_contacts_one_by_one(m, s.states, split, n, in, out);
    }
    o.states = s.states;
    return o;
}

void expect_bitwise_equal(const Outcome& a, const Outcome& b, bool frictional) {
    const std::size_t n = a.states.size();
    for (std::size_t e = 0; e < n; ++e) {
        const ContactState sa = a.states.get(e), sb = b.states.get(e);
        EXPECT_EQ(sa.in_contact, sb.in_contact) << "entry " << e;
        EXPECT_TRUE(same_bits(sa.contact_ratio_sqrt, sb.contact_ratio_sqrt)) << "entry " << e;
        EXPECT_TRUE(same_bits(sa.pointer_lo, sb.pointer_lo)) << "entry " << e;
        EXPECT_TRUE(same_bits(sa.pointer_hi, sb.pointer_hi)) << "entry " << e;
        EXPECT_TRUE(same_bits(sa.normal, sb.normal)) << "entry " << e;
        EXPECT_TRUE(same_bits(sa.twist, sb.twist)) << "entry " << e;
    }
    for (std::size_t e = 0; e < n; ++e) {
        EXPECT_TRUE(same_bits(a.force[e], b.force[e])) << "entry " << e;
        if (frictional) {
            EXPECT_TRUE(same_bits(a.torque_lo[e], b.torque_lo[e])) << "entry " << e;
            EXPECT_TRUE(same_bits(a.torque_hi[e], b.torque_hi[e])) << "entry " << e;
        }
    }
    ASSERT_EQ(a.events.size(), b.events.size());
    for (std::size_t k = 0; k < a.events.size(); ++k) {
        EXPECT_EQ(a.events[k].entry, b.events[k].entry);
        EXPECT_EQ(a.events[k].created, b.events[k].created);
        EXPECT_TRUE(same_bits(a.events[k].forces.force_lo, b.events[k].forces.force_lo));
    }
    for (const EnergyChannelInfo& row : energy_channel_table) {
        EXPECT_TRUE(same_bits(a.tally.dissipated[row.channel], b.tally.dissipated[row.channel]))
            << row.name << ": " << a.tally.dissipated[row.channel] << " vs "
            << b.tally.dissipated[row.channel];
    }
    EXPECT_EQ(a.tally.connections, b.tally.connections);
    EXPECT_EQ(a.tally.disconnections, b.tally.disconnections);
    EXPECT_EQ(a.bad, b.bad);
}

struct ModelCase {
    const char* name;
    bool friction;
    double t_vis;  // [s]
};
const ModelCase models[] = {{"frictional_tvis0", true, 0.0},
                            {"frictional_tvis6", true, 6e-12},
                            {"frictionless_tvis0", false, 0.0},
                            {"frictionless_tvis6", false, 6e-12}};

TEST(ContactBlock, EqualsOneByOneBitwiseForEveryModelAndLaneKind) {
    // Both ways of booking a clamp: the clamp lanes must book what evaluate() books.
    for (const ClampDissipation mode : {ClampDissipation::PlasticWork, ClampDissipation::ExactDrop})
        for (const ModelCase& mc : models) {
            SCOPED_TRACE(std::string(mc.name) + ", " + std::string(to_string(mode)));
            const ContactModel m = ContactModel::make(ice, mc.friction, mc.t_vis, mode);
            for (const std::size_t entries : {1u, 15u, 16u, 17u, 100u, 333u}) {
                SCOPED_TRACE(entries);
                const Scene s = make_scene(entries, 7 + entries);
                const Outcome one = run(m, s, false);
                const Outcome blocked = run(m, s, true);
                expect_bitwise_equal(blocked, one, mc.friction);
                if (entries == 333) {
                    // The scene exercises what it claims: events both ways, clamps and drag.
                    EXPECT_GT(one.tally.connections, 0);
                    EXPECT_GT(one.tally.disconnections, 0);
                    if (mc.friction) {
                        EXPECT_GT(one.tally.dissipated[EnergyChannel::Sliding], 0.0);
                        EXPECT_GT(one.tally.dissipated[EnergyChannel::Rolling], 0.0);
                        EXPECT_GT(one.tally.dissipated[EnergyChannel::Twisting], 0.0);
                    }
                    if (mc.t_vis > 0.0) {
                        EXPECT_NE(one.tally.dissipated[EnergyChannel::Viscous], 0.0);
                    }
                }
            }
        }
}

TEST(ContactBlock, ReportsTheSameFirstNonFiniteEntry) {
    for (const ModelCase& mc : models) {
        SCOPED_TRACE(mc.name);
        const ContactModel m = ContactModel::make(ice, mc.friction, mc.t_vis);
        Scene s = make_scene(40, 3);
        // A live contact (kind 4) with an infinite relative velocity: non-finite drag, or for
        // T_vis = 0 non-finite twist; both later entries 22 and 31 are live ones too.
        for (const std::size_t e : {31u, 22u}) {
            s.v[2 * e] = Vec3::Constant(std::numeric_limits<double>::infinity());
            s.w[2 * e] = Vec3::Constant(std::numeric_limits<double>::infinity());
        }
        const Outcome one = run(m, s, false);
        const Outcome blocked = run(m, s, true);
        EXPECT_EQ(blocked.bad, one.bad);
        if (mc.friction || mc.t_vis > 0.0) {
            EXPECT_EQ(one.bad, 22);
        }
    }
}

}  // namespace
}  // namespace dem
