#include "engine/contact/model.hpp"

#include <cmath>
#include <sstream>

#include "engine/core/errors.hpp"

namespace dem {

ContactModel ContactModel::make(const MaterialConstants& c, bool friction,
                                double viscoelastic_time) {
    if (!(std::isfinite(viscoelastic_time) && viscoelastic_time >= 0.0)) {
        std::ostringstream os;
        os << "viscoelastic time T_vis = " << viscoelastic_time
           << " s is not allowed: it must be finite and >= 0 (0 switches the drag off)";
        throw ConfigError(os.str());
    }
    ContactModel m{NormalJkr::from(c), std::nullopt, std::nullopt, std::nullopt, std::nullopt};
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
        // Breaking [physics.md §2.2]: the normal potential at the end of the branch and the
        // spring energy vanish with the contact (§3.5, §10.9).
        double released = jkr.breaking_potential();
        if (!m.is_frictionless()) {
            released += pointer_springs_energy(m, s.pointer_lo, s.pointer_hi, n_c);
            if (m.twisting) released += m.twisting->potential(s.twist);
        }
        tally.dissipated_connection += released;
        tally.disconnections += 1;
        s = ContactState{};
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
        tally.dissipated_viscous += f_drag * v_rel * dt;
    }
    out.force_lo = f_normal * n_c;
    if (m.is_frictionless()) return out;

    Vec3& n_i = s.pointer_lo;
    Vec3& n_j = s.pointer_hi;
    // Clamps, sliding then rolling [physics.md §3.4, §10.10], booking the exact drop.
    if (m.sliding || m.rolling) {
        const double u0 = pointer_springs_energy(m, n_i, n_j, n_c);
        if (m.sliding && m.sliding->clamp(n_i, n_j, n_c)) {
            const double u1 = pointer_springs_energy(m, n_i, n_j, n_c);
            tally.dissipated_sliding += u0 - u1;
            if (m.rolling && m.rolling->clamp(n_i, n_j)) {
                tally.dissipated_rolling += u1 - pointer_springs_energy(m, n_i, n_j, n_c);
            }
        } else if (m.rolling && m.rolling->clamp(n_i, n_j)) {
            tally.dissipated_rolling += u0 - pointer_springs_energy(m, n_i, n_j, n_c);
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
        if (m.twisting->clamp(s.twist)) {
            tally.dissipated_twisting += m.twisting->potential(phi0) - m.twisting->potential(s.twist);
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
