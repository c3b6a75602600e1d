#include "engine/contact/model.hpp"

#include <cmath>
#include <sstream>

#include "engine/core/errors.hpp"

namespace dem {

ContactModel ContactModel::make(const MaterialConstants& c, bool friction,
                                double viscoelastic_time, ClampDissipation clamp_dissipation) {
    if (!(std::isfinite(viscoelastic_time) && viscoelastic_time >= 0.0)) {
        std::ostringstream os;
        os << "viscoelastic time T_vis = " << viscoelastic_time
           << " s is not allowed: it must be finite and >= 0 (0 switches the drag off)";
        throw ConfigError(os.str());
    }
    ContactModel m{NormalJkr::from(c), std::nullopt, std::nullopt, std::nullopt, std::nullopt,
                   clamp_dissipation};
    if (viscoelastic_time > 0.0) m.damping = ViscousDamping::from(c, viscoelastic_time);
    if (friction) {
        m.sliding = SlidingSpring::from(c);
        m.rolling = RollingSpring::from(c);
        m.twisting = TwistingSpring::from(c);
    }
    return m;
}

namespace {

/// U_s + U_r of the pointers (the two modes a pointer clamp can change) [J].
double pointer_springs_energy(const ContactModel& m, const Vec3& n_i, const Vec3& n_j,
                              const Vec3& n_c) {
    double u = 0.0;
    if (m.sliding) u += m.sliding->potential(m.sliding->displacement(n_i, n_j, n_c));
    if (m.rolling) u += m.rolling->potential(m.rolling->displacement(n_i, n_j));
    return u;
}

}  // namespace

ContactForces evaluate(const ContactModel& m, const PairMotion& motion, double dt,
                       ContactState& s, ContactTally& tally) {
    ContactForces out;
    const NormalJkr& jkr = m.normal;
    const double contact_distance = 2.0 * jkr.radius;  // 2 r1 [m]
    const double d2 = motion.separation.squaredNorm();
    if (!s.in_contact && d2 > contact_distance * contact_distance) return out;

    const double d = std::sqrt(d2);                  // centre distance [m]
    const Vec3 n_c = motion.separation / d;          // contact normal, hi → lo [1]
    const double delta = contact_distance - d;       // compression δ [m]

    if (s.in_contact && delta < -jkr.critical_compression) {
        // Breaking [physics.md §2.2]. The step overshot −δ_c; the branch is continued with
        // its end force F_E(−δ_c), the force the integrator applies in this step's closing
        // half kick, so the booked potential is U_n(−δ_c) + F_E(−δ_c)(δ + δ_c) (§10.9), plus
        // the spring energy that vanishes with the contact (§3.5).
        const double f_end = jkr.breaking_force();
        double released = jkr.breaking_potential() + f_end * (delta + jkr.critical_compression);
        if (!m.is_frictionless()) {
            released += pointer_springs_energy(m, s.pointer_lo, s.pointer_hi, n_c);
            if (m.twisting) released += m.twisting->potential(s.twist);
        }
        tally.dissipated_connection += released;
        tally.disconnections += 1;
        s = ContactState{};
        out.force_lo = f_end * n_c;
        return out;
    }

    const bool created = !s.in_contact;
    const double x = jkr.sqrt_contact_ratio_at(delta);  // sqrt(a/a0) [1]
    if (created) {
        // Creation at first touch [physics.md §2.2]; pointers n_i = −n_c, n_j = +n_c (§3.0).
        s.in_contact = true;
        s.pointer_lo = -n_c;
        s.pointer_hi = n_c;
        s.normal = n_c;
        s.twist = 0.0;
        tally.dissipated_connection -= jkr.potential(x);
        tally.connections += 1;
    }

    double f_normal = jkr.force(x);  // F_E [N], physics.md §2.4
    if (m.damping) {
        const double a = jkr.contact_radius0 * x * x;             // contact radius [m]
        const double v_rel = -motion.velocity.dot(n_c);           // dδ/dt [m s^-1]
        const double f_drag = m.damping->force(a, v_rel);         // F_D [N], physics.md §4
        f_normal += f_drag;
        // A contact created in this step acts from the next opening half kick only (see
        // model.hpp), i.e. for Δt/2 with this force.
        tally.dissipated_viscous += f_drag * v_rel * (created ? 0.5 * dt : dt);
    }
    out.force_lo = f_normal * n_c;
    if (m.is_frictionless()) return out;

    Vec3& n_i = s.pointer_lo;
    Vec3& n_j = s.pointer_hi;
    // Clamps, sliding then rolling [physics.md §3.4, §10.10]. The drop of U_s + U_r is
    // measured around each clamp; PlasticWork takes ½k(overshoot)² off it.
    const bool plastic_work = m.clamp_dissipation == ClampDissipation::PlasticWork;
    if (m.sliding || m.rolling) {
        double u_before = pointer_springs_energy(m, n_i, n_j, n_c);
        if (m.sliding) {
            const double over = m.sliding->clamp(n_i, n_j, n_c);
            if (over > 0.0) {
                const double u_after = pointer_springs_energy(m, n_i, n_j, n_c);
                tally.dissipated_sliding += u_before - u_after -
                                            (plastic_work ? m.sliding->potential_of(over) : 0.0);
                u_before = u_after;
            }
        }
        if (m.rolling) {
            const double over = m.rolling->clamp(n_i, n_j);
            if (over > 0.0) {
                tally.dissipated_rolling += u_before - pointer_springs_energy(m, n_i, n_j, n_c) -
                                            (plastic_work ? m.rolling->potential_of(over) : 0.0);
            }
        }
    }
    if (m.sliding) m.sliding->add(n_i, n_j, n_c, d, out.force_lo, out.torque_lo, out.torque_hi);
    if (m.rolling) m.rolling->add(n_i, n_j, out.torque_lo, out.torque_hi);
    if (m.twisting) {
        if (!created && dt > 0.0) {
            const Vec3 n_mid = (s.normal + n_c).normalized();  // n_c at the half step [1]
            s.twist += dt * motion.angular_velocity.dot(n_mid);  // physics.md §3.3
        }
        const double phi0 = s.twist;
        const double over = m.twisting->clamp(s.twist);
        if (over > 0.0) {
            tally.dissipated_twisting += m.twisting->potential(phi0) - m.twisting->potential(s.twist) -
                                         (plastic_work ? m.twisting->potential(over) : 0.0);
        }
        m.twisting->add(s.twist, n_c, out.torque_lo, out.torque_hi);
    }
    s.normal = n_c;
    return out;
}

ContactPotential potential(const ContactModel& m, const Vec3& separation, const ContactState& s) {
    ContactPotential u;
    if (!s.in_contact) return u;
    const double d = separation.norm();
    const Vec3 n_c = separation / d;
    const double delta = 2.0 * m.normal.radius - d;
    u.normal = m.normal.potential(m.normal.sqrt_contact_ratio_at(delta));
    if (m.sliding) u.sliding = m.sliding->potential(m.sliding->displacement(s.pointer_lo, s.pointer_hi, n_c));
    if (m.rolling) u.rolling = m.rolling->potential(m.rolling->displacement(s.pointer_lo, s.pointer_hi));
    if (m.twisting) u.twisting = m.twisting->potential(s.twist);
    return u;
}

}  // namespace dem
