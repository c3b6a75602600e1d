#include "engine/contact/contact_block.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "engine/integrate/velocity_verlet.hpp"

namespace dem {
namespace {

/// Entries per block: two AVX-512 vectors of doubles, four AVX2 ones, eight SSE2 ones.
constexpr int block_size = 16;

/// All nine components finite, tested on their sum (as Simulation did per contact).
bool finite(const ContactForces& f) {
    return std::isfinite((f.force_lo + f.torque_lo + f.torque_hi).sum());
}

/// n (3 − |n|²)/2: back to unit length after a rotation (see Simulation).
Vec3 unit_again(const Vec3& n) { return (0.5 * (3.0 - n.squaredNorm())) * n; }

/// Entry e through evaluate() with its pointers already turned: updates its history, appends
/// its event and the first non-finite entry, and returns the forces the entry stores. They
/// are F(t + Δt) for the next opening kick: a contact created now acts from then on (its
/// event takes it out of this closing kick); one broken now acts in this closing kick only,
/// through its event, so it stores zero.
ContactForces evaluate_and_book(const ContactModel& m, ContactArrays& states, std::size_t e,
                                ContactState s, const PairMotion& motion, double dt,
                                const ContactPhaseOutput& out) {
    const bool was_in_contact = s.in_contact;
    const ContactForces f = evaluate(m, motion, dt, s, *out.tally);
    states.set(e, s);
    if (was_in_contact != s.in_contact) {
        out.events->push_back({static_cast<std::uint32_t>(e), f, s.in_contact});
    }
    if (*out.bad_entry < 0 && !finite(f)) *out.bad_entry = static_cast<std::int64_t>(e);
    return was_in_contact && !s.in_contact ? ContactForces{} : f;
}

/// Entry e's force, and its torques unless frictionless, into the entry's outputs.
[[gnu::always_inline]] inline void write_entry(const ContactPhaseOutput& out, std::size_t e,
                                               const ContactForces& f, bool torques) {
    out.force[e] = f.force_lo;
    if (torques) {
        out.torque_lo[e] = f.torque_lo;
        out.torque_hi[e] = f.torque_hi;
    }
}

/// One entry, the reference the block kernel reproduces.
void evaluate_one(const ContactModel& m, ContactArrays& states, std::size_t e,
                  const ContactPhaseInput& in, const ContactPhaseOutput& out) {
    const bool frictionless = m.is_frictionless();
    ContactState s = states.get(e);
    const std::uint32_t i = in.lo[e];
    const std::uint32_t j = in.hi[e];
    if (in.rotate_pointers && s.in_contact) {
        // Each pointer turns with its particle by the half-step ω over Δt (physics.md §5.2);
        // ω is not kicked again until the gather.
        s.pointer_lo = unit_again(cayley_rotate(in.dt * in.angular_velocity[i], s.pointer_lo));
        s.pointer_hi = unit_again(cayley_rotate(in.dt * in.angular_velocity[j], s.pointer_hi));
    }
    PairMotion motion{in.position[i] - in.position[j], in.velocity[i] - in.velocity[j],
                      frictionless ? Vec3::Zero().eval()
                                   : (in.angular_velocity[i] - in.angular_velocity[j]).eval()};
    write_entry(out, e, evaluate_and_book(m, states, e, s, motion, in.dt, out), !frictionless);
}

/// SlidingSpring::displacement of lane arithmetic: ζ = r1 (Δn − (Δn·n_c) n_c) [m] for
/// pointers a (lo), b (hi), Δn = a − b, normal c and r1 = r_s; returns Δn·n_c [1].
[[gnu::always_inline]] inline double sliding_displacement(double ax, double ay, double az,
                                                          double bx, double by, double bz,
                                                          double cx, double cy, double cz,
                                                          double r_s, double (&zeta)[3]) {
    const double dx = ax - bx, dy = ay - by, dz = az - bz;
    const double dn_n = (dx * cx + dy * cy) + dz * cz;
    zeta[0] = r_s * (dx - dn_n * cx);
    zeta[1] = r_s * (dy - dn_n * cy);
    zeta[2] = r_s * (dz - dn_n * cz);
    return dn_n;
}

/// RollingSpring::displacement of lane arithmetic: ξ = R (a + b) [m], R = r_r.
[[gnu::always_inline]] inline void rolling_displacement(double ax, double ay, double az,
                                                        double bx, double by, double bz,
                                                        double r_r, double (&xi)[3]) {
    xi[0] = r_r * (ax + bx);
    xi[1] = r_r * (ay + by);
    xi[2] = r_r * (az + bz);
}

/// Both pointer displacements, ζ (sliding_displacement) and ξ (rolling_displacement) [m].
[[gnu::always_inline]] inline void pointer_displacements(double ax, double ay, double az,
                                                         double bx, double by, double bz,
                                                         double cx, double cy, double cz,
                                                         double r_s, double r_r,
                                                         double (&zeta)[3], double (&xi)[3]) {
    (void)sliding_displacement(ax, ay, az, bx, by, bz, cx, cy, cz, r_s, zeta);
    rolling_displacement(ax, ay, az, bx, by, bz, r_r, xi);
}

/// |u|² as Eigen's squaredNorm() forms it.
[[gnu::always_inline]] inline double squared_norm(const double (&u)[3]) {
    return (u[0] * u[0] + u[1] * u[1]) + u[2] * u[2];
}

/// detail::pointer_springs_energy of lane arithmetic: U_s + U_r = ½k_s|ζ|² + ½k_r|ξ|² [J].
[[gnu::always_inline]] inline double pointer_springs_energy(const double (&zeta)[3],
                                                            const double (&xi)[3],
                                                            double half_k_s, double half_k_r) {
    return half_k_s * squared_norm(zeta) + half_k_r * squared_norm(xi);
}

/// shifted_pointer (engine/contact/pointer.hpp) of lane arithmetic: p ← normalise(p − α s e),
/// α = 1/[1 − (p·ê)²].
[[gnu::always_inline]] inline void shifted_pointer(double& px, double& py, double& pz, double ex,
                                                   double ey, double ez, double s) {
    const double e2 = (ex * ex + ey * ey) + ez * ez;
    const double pe = (px * ex + py * ey) + pz * ez;
    const double alpha = 1.0 / (1.0 - pe * pe / e2);
    const double as = alpha * s;
    const double qx = px - as * ex, qy = py - as * ey, qz = pz - as * ez;
    const double q2 = (qx * qx + qy * qy) + qz * qz;
    const double root = std::sqrt(q2);
    const double norm = q2 > 0.0 ? root : 1.0;  // as Eigen's normalized(): q / 1 = q
    px = qx / norm;
    py = qy / norm;
    pz = qz / norm;
}

/// The constants of the three springs as spring_forces() uses them.
struct SpringConstants {
    double r_s;     ///< r1 of the sliding spring [m]
    double k_s_r;   ///< k_s r1 [N]
    double k_r_rr;  ///< k_r R² [N m]
    double k_t;     ///< k_t [N m rad^-2]
};

/// SlidingSpring::add, RollingSpring::add and TwistingSpring::add of one lane, each product in
/// the member functions' order: the sliding force on lo [N] and the torques on lo and hi
/// [N m] (from zero), for pointers a (lo) and b (hi), normal c, centre distance d [m] and
/// twist p [rad].
[[gnu::always_inline]] inline void spring_forces(const SpringConstants& k, double ax, double ay,
                                                 double az, double bx, double by, double bz,
                                                 double cx, double cy, double cz, double d,
                                                 double p, double (&force)[3],
                                                 double (&torque_lo)[3], double (&torque_hi)[3]) {
    double zeta[3];
    const double dn_n = sliding_displacement(ax, ay, az, bx, by, bz, cx, cy, cz, k.r_s, zeta);
    const double zx = zeta[0], zy = zeta[1], zz = zeta[2];
    const double c = k.k_s_r * dn_n / d;
    force[0] = c * zx, force[1] = c * zy, force[2] = c * zz;
    double tax = 0.0, tay = 0.0, taz = 0.0;
    double tbx = 0.0, tby = 0.0, tbz = 0.0;
    tax -= k.k_s_r * (ay * zz - az * zy);
    tay -= k.k_s_r * (az * zx - ax * zz);
    taz -= k.k_s_r * (ax * zy - ay * zx);
    tbx += k.k_s_r * (by * zz - bz * zy);
    tby += k.k_s_r * (bz * zx - bx * zz);
    tbz += k.k_s_r * (bx * zy - by * zx);
    // Rolling: k_r R² n_i × n_j.
    const double rx = k.k_r_rr * (ay * bz - az * by);
    const double ry = k.k_r_rr * (az * bx - ax * bz);
    const double rz = k.k_r_rr * (ax * by - ay * bx);
    tax -= rx, tay -= ry, taz -= rz;
    tbx += rx, tby += ry, tbz += rz;
    // Twisting: k_t φ n_c.
    const double kp = k.k_t * p;
    const double tx = kp * cx, ty = kp * cy, tz = kp * cz;
    tax -= tx, tay -= ty, taz -= tz;
    tbx += tx, tby += ty, tbz += tz;
    torque_lo[0] = tax, torque_lo[1] = tay, torque_lo[2] = taz;
    torque_hi[0] = tbx, torque_hi[1] = tby, torque_hi[2] = tbz;
}

/**
 * Entries [b, b + n), n ≤ block_size. Frictional: all three springs (rolling, sliding,
 * twisting); Damped: the viscous drag. Every expression below is the one evaluate() and the
 * components' member functions compute for the same contact, in the same order.
 */
template <bool Frictional, bool Damped>
[[gnu::always_inline]] inline void evaluate_block(const ContactModel& m, ContactArrays& st,
                                                  std::size_t b, int n, const ContactPhaseInput& in,
                                                  const ContactPhaseOutput& out) {
    // Masks are doubles, 1 or 0: compares and selects of doubles vectorise on every x86-64
    // (SSE2 has no 64-bit integer compare), so the portable build vectorises too.
    using Mask = double;
    const NormalJkr& jkr = m.normal;
    const double dt = in.dt;
    const double contact_distance = 2.0 * jkr.radius;  // 2 r1 [m]
    const double contact_distance2 = contact_distance * contact_distance;
    const double min_delta = -jkr.critical_compression;  // breaking below it [m]

    // Gathered kinematics (lo minus hi), as PairMotion holds them. One object, so the
    // scalar gather loop addresses every array from one base (as separate arrays, each
    // base address took a register, and most were spilled and reloaded per store).
    struct alignas(64) Gathered {
        double sx[block_size], sy[block_size], sz[block_size];     // [m]
        double vx[block_size], vy[block_size], vz[block_size];     // [m s^-1], if Damped
        double wx[block_size], wy[block_size], wz[block_size];     // [rad s^-1]
        double wix[block_size], wiy[block_size], wiz[block_size];  // ω_lo
        double wjx[block_size], wjy[block_size], wjz[block_size];  // ω_hi
        Mask was_in[block_size];
    } gathered;
    auto &sx = gathered.sx, &sy = gathered.sy, &sz = gathered.sz;
    auto &vx = gathered.vx, &vy = gathered.vy, &vz = gathered.vz;
    auto &wx = gathered.wx, &wy = gathered.wy, &wz = gathered.wz;
    auto &wix = gathered.wix, &wiy = gathered.wiy, &wiz = gathered.wiz;
    auto &wjx = gathered.wjx, &wjy = gathered.wjy, &wjz = gathered.wjz;
    auto& was_in = gathered.was_in;
    for (int l = 0; l < n; ++l) {
        const std::size_t e = b + static_cast<std::size_t>(l);
        const std::uint32_t i = in.lo[e];
        const std::uint32_t j = in.hi[e];
        const Vec3& xi = in.position[i];
        const Vec3& xj = in.position[j];
        sx[l] = xi.x() - xj.x();
        sy[l] = xi.y() - xj.y();
        sz[l] = xi.z() - xj.z();
        if constexpr (Damped) {  // only the drag reads the relative velocity
            const Vec3& vi = in.velocity[i];
            const Vec3& vj = in.velocity[j];
            vx[l] = vi.x() - vj.x();
            vy[l] = vi.y() - vj.y();
            vz[l] = vi.z() - vj.z();
        }
        if constexpr (Frictional) {
            const Vec3& oi = in.angular_velocity[i];
            const Vec3& oj = in.angular_velocity[j];
            wix[l] = oi.x();
            wiy[l] = oi.y();
            wiz[l] = oi.z();
            wjx[l] = oj.x();
            wjy[l] = oj.y();
            wjz[l] = oj.z();
        }
    }
    const std::uint8_t* in_contact = st.in_contact.data() + b;
#pragma omp simd
    for (int l = 0; l < n; ++l) was_in[l] = in_contact[l] != 0 ? 1.0 : 0.0;
    if constexpr (Frictional) {
#pragma omp simd
        for (int l = 0; l < n; ++l) {
            wx[l] = wix[l] - wjx[l];
            wy[l] = wiy[l] - wjy[l];
            wz[l] = wiz[l] - wjz[l];
        }
    }

    // Pointers, turned by Δt ω when the contact is live (cayley_rotate, then unit_again).
    alignas(64) double nix[block_size], niy[block_size], niz[block_size];
    alignas(64) double njx[block_size], njy[block_size], njz[block_size];
    if constexpr (Frictional) {
        const double* plx = st.pointer_lo_x.data() + b;
        const double* ply = st.pointer_lo_y.data() + b;
        const double* plz = st.pointer_lo_z.data() + b;
        const double* phx = st.pointer_hi_x.data() + b;
        const double* phy = st.pointer_hi_y.data() + b;
        const double* phz = st.pointer_hi_z.data() + b;
        const bool rotate = in.rotate_pointers;
#pragma omp simd
        for (int l = 0; l < n; ++l) {
            // One pointer: n + 2/(1 + |h|²) (h × n + h × (h × n)), h = ½ Δt ω; then unit_again.
            auto turn = [dt](double ox, double oy, double oz, double& px, double& py, double& pz) {
                const double hx = 0.5 * (dt * ox);
                const double hy = 0.5 * (dt * oy);
                const double hz = 0.5 * (dt * oz);
                const double hnx = hy * pz - hz * py;
                const double hny = hz * px - hx * pz;
                const double hnz = hx * py - hy * px;
                const double hhnx = hy * hnz - hz * hny;
                const double hhny = hz * hnx - hx * hnz;
                const double hhnz = hx * hny - hy * hnx;
                const double c = 2.0 / (1.0 + ((hx * hx + hy * hy) + hz * hz));
                const double rx = px + c * (hnx + hhnx);
                const double ry = py + c * (hny + hhny);
                const double rz = pz + c * (hnz + hhnz);
                const double k = 0.5 * (3.0 - ((rx * rx + ry * ry) + rz * rz));
                px = k * rx;
                py = k * ry;
                pz = k * rz;
            };
            double ax = plx[l], ay = ply[l], az = plz[l];
            double bx = phx[l], by = phy[l], bz = phz[l];
            turn(wix[l], wiy[l], wiz[l], ax, ay, az);
            turn(wjx[l], wjy[l], wjz[l], bx, by, bz);
            const bool turned = rotate & (was_in[l] != 0);
            nix[l] = turned ? ax : plx[l];
            niy[l] = turned ? ay : ply[l];
            niz[l] = turned ? az : plz[l];
            njx[l] = turned ? bx : phx[l];
            njy[l] = turned ? by : phy[l];
            njz[l] = turned ? bz : phz[l];
        }
    }

    // Normal: distance, events, Newton's start. A lane is live if it is (or becomes) a
    // contact; slow if evaluate() must do it (an event or Newton's fallback; a spring clamp
    // is a clamp lane of the frictional pass instead).
    alignas(64) double ncx[block_size], ncy[block_size], ncz[block_size];  // n_c [1]
    alignas(64) double dist[block_size], q[block_size], root[block_size];
    alignas(64) Mask live[block_size], slow[block_size], active[block_size];
    const double* ratio = st.contact_ratio_sqrt.data() + b;
#pragma omp simd
    for (int l = 0; l < n; ++l) {
        const double d2 = (sx[l] * sx[l] + sy[l] * sy[l]) + sz[l] * sz[l];
        const bool in_contact = was_in[l] != 0;
        const bool is_live = in_contact | !(d2 > contact_distance2);
        const double d = std::sqrt(d2);
        const double inv_d = 1.0 / d;
        ncx[l] = inv_d * sx[l];
        ncy[l] = inv_d * sy[l];
        ncz[l] = inv_d * sz[l];
        const double delta = contact_distance - d;
        q[l] = delta / jkr.compression0;
        dist[l] = d;
        root[l] = ratio[l];
        const bool event = !in_contact | (delta < min_delta);
        const bool is_slow = is_live & (event | !(q[l] >= NormalJkr::newton_q_min));
        live[l] = is_live ? 1.0 : 0.0;
        slow[l] = is_slow ? 1.0 : 0.0;
        active[l] = is_live & !is_slow ? 1.0 : 0.0;
    }
    // NormalJkr::newton, lane by lane: a lane stops when its step is below the tolerance,
    // and fails (slow) at a non-positive slope or after newton_max_steps steps.
    for (int k = 0; k < NormalJkr::newton_max_steps; ++k) {
        Mask any = 0.0;
#pragma omp simd reduction(max : any)
        for (int l = 0; l < n; ++l) {
            const double x = root[l];
            const double slope = 12.0 * x * x * x - 2.0;
            const double step = NormalJkr::newton_step(q[l], x, slope);
            const bool go = active[l] != 0;
            const bool fails = go & !(slope > 0.0);
            const bool moves = go & !fails;
            root[l] = moves ? x - step : x;
            const bool still = moves & !(std::abs(step) < NormalJkr::newton_tolerance);
            slow[l] = fails ? 1.0 : slow[l];
            active[l] = still ? 1.0 : 0.0;
            any = std::max(any, still ? 1.0 : 0.0);
        }
        if (any == 0.0) break;
    }

    alignas(64) double fx[block_size], fy[block_size], fz[block_size];  // on lo [N]
    alignas(64) double viscous[block_size];                              // E_dis,v [J]
    // NormalJkr::force and ViscousDamping::force written out, their constants hoisted
    // (4 F_c, a0 and the drag coefficient, each product in the order the member functions
    // form it), and the Newton flag folded in its own loop: as one loop calling the member
    // functions, GCC 12 left this loop scalar in every compilation.
    const double four_f_c = 4.0 * jkr.pull_off_force;
    const double a0 = jkr.contact_radius0;
    const double drag = Damped ? m.damping->coefficient : 0.0;
#pragma omp simd
    for (int l = 0; l < n; ++l) {
        slow[l] = active[l] != 0 ? 1.0 : slow[l];  // not converged in newton_max_steps
    }
#pragma omp simd
    for (int l = 0; l < n; ++l) {
        const bool fast = (live[l] != 0) & (slow[l] == 0);
        const double x = root[l];
        const double x3 = x * x * x;
        double f_normal = four_f_c * (x3 * x3 - x3);  // F_E
        double dis = 0.0;
        if constexpr (Damped) {
            const double a = a0 * x * x;  // contact radius [m]
            const double v_rel = -((vx[l] * ncx[l] + vy[l] * ncy[l]) + vz[l] * ncz[l]);
            const double f_drag = drag * a * v_rel;  // F_D
            f_normal += f_drag;
            dis = f_drag * v_rel * dt;
        }
        viscous[l] = fast ? dis : 0.0;
        fx[l] = fast ? f_normal * ncx[l] : 0.0;
        fy[l] = fast ? f_normal * ncy[l] : 0.0;
        fz[l] = fast ? f_normal * ncz[l] : 0.0;
    }

    alignas(64) double tlx[block_size], tly[block_size], tlz[block_size];  // on lo [N m]
    alignas(64) double thx[block_size], thy[block_size], thz[block_size];  // on hi [N m]
    alignas(64) double phi[block_size];                                    // φ [rad]
    // Lanes whose only departure from the fast path is a spring clamp: the clamp pass below
    // does them, with what each clamp dissipates (booked in entry order at the end).
    alignas(64) Mask clamp_lane[block_size];
    alignas(64) double dis_sliding[block_size], dis_rolling[block_size], dis_twisting[block_size];
    alignas(64) Mask books_sliding[block_size], books_rolling[block_size], books_twisting[block_size];
    Mask any_clamp = 0.0, any_slide = 0.0, any_roll = 0.0;  // over the clamp lanes
    if constexpr (Frictional) {
        const SlidingSpring& sliding = *m.sliding;
        const RollingSpring& rolling = *m.rolling;
        const TwistingSpring& twisting = *m.twisting;
        const double zeta_crit2 = sliding.critical_displacement * sliding.critical_displacement;
        const double xi_crit2 = rolling.critical_displacement * rolling.critical_displacement;
        const double k_s_r = sliding.stiffness * sliding.radius;
        const double k_r_rr = rolling.stiffness * rolling.reduced_radius * rolling.reduced_radius;
        const SpringConstants springs{sliding.radius, k_s_r, k_r_rr, twisting.stiffness};
        const double* nmx = st.normal_x.data() + b;
        const double* nmy = st.normal_y.data() + b;
        const double* nmz = st.normal_z.data() + b;
        const double* tw = st.twist.data() + b;
#pragma omp simd reduction(max : any_clamp, any_slide, any_roll)
        for (int l = 0; l < n; ++l) {
            // The displacements ζ and ξ of the turned pointers, against their critical ones.
            double zeta[3], xi[3];
            pointer_displacements(nix[l], niy[l], niz[l], njx[l], njy[l], njz[l], ncx[l], ncy[l],
                                  ncz[l], sliding.radius, rolling.reduced_radius, zeta, xi);
            const bool slides = !(squared_norm(zeta) <= zeta_crit2);
            const bool rolls = !(squared_norm(xi) <= xi_crit2);
            // Twist: φ += Δt (ω_i − ω_j)·n_mid, n_mid = normalise(n_c,old + n_c).
            const double ux = nmx[l] + ncx[l];
            const double uy = nmy[l] + ncy[l];
            const double uz = nmz[l] + ncz[l];
            const double inv_u = 1.0 / std::sqrt((ux * ux + uy * uy) + uz * uz);
            const double mx = inv_u * ux;
            const double my = inv_u * uy;
            const double mz = inv_u * uz;
            const double p = tw[l] + dt * ((wx[l] * mx + wy[l] * my) + wz[l] * mz);
            const bool twists = !(std::abs(p) - twisting.critical_angle <= 0.0);
            const bool clamps = slides | rolls | twists;
            const bool fast = (live[l] != 0) & (slow[l] == 0);
            clamp_lane[l] = fast & clamps ? 1.0 : 0.0;
            any_clamp = std::max(any_clamp, clamp_lane[l]);
            any_slide = std::max(any_slide, fast & slides ? 1.0 : 0.0);
            any_roll = std::max(any_roll, fast & rolls ? 1.0 : 0.0);
            const bool keep = fast & !clamps;
            double sf[3], ta[3], tb[3];
            spring_forces(springs, nix[l], niy[l], niz[l], njx[l], njy[l], njz[l], ncx[l], ncy[l],
                          ncz[l], dist[l], p, sf, ta, tb);
            fx[l] = keep ? fx[l] + sf[0] : fx[l];
            fy[l] = keep ? fy[l] + sf[1] : fy[l];
            fz[l] = keep ? fz[l] + sf[2] : fz[l];
            tlx[l] = keep ? ta[0] : 0.0;
            tly[l] = keep ? ta[1] : 0.0;
            tlz[l] = keep ? ta[2] : 0.0;
            thx[l] = keep ? tb[0] : 0.0;
            thy[l] = keep ? tb[1] : 0.0;
            thz[l] = keep ? tb[2] : 0.0;
            phi[l] = p;
        }

        // The clamp pass: evaluate()'s clamps, sliding then rolling on the turned pointers,
        // then the twist; the forces and torques of the clamped springs; and what each clamp
        // dissipates, under ClampDissipation. Expression for expression as evaluate() and the
        // springs' clamp(), add() and potential() compute them, so the lanes come out
        // bitwise as evaluate() gives them. Every lane is computed and only clamp lanes are
        // kept: the others may hold an infinity or a NaN here (a clamp that does not act).
        if (any_clamp != 0.0) {
            const bool plastic_work = m.clamp_dissipation == ClampDissipation::PlasticWork;
            const double r_s = sliding.radius, r_r = rolling.reduced_radius;
            const double half_k_s = 0.5 * sliding.stiffness;
            const double half_k_r = 0.5 * rolling.stiffness;
            const double half_k_t = 0.5 * twisting.stiffness;
            // One pointer clamp, SlidingSpring::clamp (sliding_mode) or RollingSpring::clamp,
            // in place on the lanes' pointers a (lo) and b (hi): where the displacement, ζ or
            // ξ, exceeds `crit`, the pointers shift by shift_a and shift_b along its excess,
            // and the drop of U_s + U_r, less the plastic work, goes to `dissipated`, booked
            // where the clamp acts (`books`).
            alignas(64) double ax[block_size], ay[block_size], az[block_size];
            alignas(64) double bx[block_size], by[block_size], bz[block_size];
#pragma omp simd
            for (int l = 0; l < n; ++l) {
                ax[l] = nix[l], ay[l] = niy[l], az[l] = niz[l];
                bx[l] = njx[l], by[l] = njy[l], bz[l] = njz[l];
            }
            auto clamp_pass = [&](auto sliding_mode, double crit2, double crit, double shift_a,
                                  double shift_b, double half_k, double* dissipated,
                                  Mask* books) __attribute__((always_inline)) {
#pragma omp simd
                for (int l = 0; l < n; ++l) {
                    const double cx = ncx[l], cy = ncy[l], cz = ncz[l];
                    double zeta[3], xi[3];
                    pointer_displacements(ax[l], ay[l], az[l], bx[l], by[l], bz[l], cx, cy, cz,
                                          r_s, r_r, zeta, xi);
                    const double e_before = pointer_springs_energy(zeta, xi, half_k_s, half_k_r);
                    // The displacement this clamp limits [m].
                    const double(&disp)[3] = decltype(sliding_mode)::value ? zeta : xi;
                    const double ux = disp[0], uy = disp[1], uz = disp[2];
                    const double u2 = squared_norm(disp);
                    const bool clamps = (clamp_lane[l] != 0) & !(u2 <= crit2);
                    const double u = std::sqrt(u2);
                    const double k = 1.0 - crit / u;
                    const double ex = k * ux, ey = k * uy, ez = k * uz;  // excess [m]
                    double sax = ax[l], say = ay[l], saz = az[l];
                    double sbx = bx[l], sby = by[l], sbz = bz[l];
                    shifted_pointer(sax, say, saz, ex, ey, ez, shift_a);
                    shifted_pointer(sbx, sby, sbz, ex, ey, ez, shift_b);
                    ax[l] = clamps ? sax : ax[l];
                    ay[l] = clamps ? say : ay[l];
                    az[l] = clamps ? saz : az[l];
                    bx[l] = clamps ? sbx : bx[l];
                    by[l] = clamps ? sby : by[l];
                    bz[l] = clamps ? sbz : bz[l];
                    const double over = clamps ? u - crit : 0.0;
                    double zeta_after[3], xi_after[3];
                    pointer_displacements(ax[l], ay[l], az[l], bx[l], by[l], bz[l], cx, cy, cz,
                                          r_s, r_r, zeta_after, xi_after);
                    const double e_after =
                        pointer_springs_energy(zeta_after, xi_after, half_k_s, half_k_r);
                    const double plastic = plastic_work ? (half_k * over) * over : 0.0;
                    dissipated[l] = (e_before - e_after) - plastic;
                    books[l] = over > 0.0 ? 1.0 : 0.0;
                }
            };
            // SlidingSpring::clamp, then RollingSpring::clamp on the pointers it left. A
            // pass no lane needs is skipped (most clamps roll or twist; sliding is rare): a
            // lane that does not slide keeps its pointers, so its rolling test above holds.
            if (any_slide != 0.0) {
                const double shift_s = 1.0 / (2.0 * r_s);
                clamp_pass(std::true_type{}, zeta_crit2, sliding.critical_displacement, shift_s,
                           -shift_s, half_k_s, dis_sliding, books_sliding);
            } else {
                std::fill_n(books_sliding, n, 0.0);
            }
            if (any_slide != 0.0 || any_roll != 0.0) {
                const double shift_r = 1.0 / (2.0 * r_r);
                clamp_pass(std::false_type{}, xi_crit2, rolling.critical_displacement, shift_r,
                           shift_r, half_k_r, dis_rolling, books_rolling);
            } else {
                std::fill_n(books_rolling, n, 0.0);
            }
            // TwistingSpring::clamp of the updated twist; the forces and torques of the
            // clamped springs (SlidingSpring::add, RollingSpring::add, TwistingSpring::add),
            // as the fast path above computes them.
#pragma omp simd
            for (int l = 0; l < n; ++l) {
                const bool keep = clamp_lane[l] != 0;
                const double p = phi[l];
                const double over_t = std::abs(p) - twisting.critical_angle;
                const bool twists = !(over_t <= 0.0);
                const double p_clamped = twists ? std::copysign(twisting.critical_angle, p) : p;
                const double plastic_t = plastic_work ? (half_k_t * over_t) * over_t : 0.0;
                dis_twisting[l] =
                    ((half_k_t * p) * p - (half_k_t * p_clamped) * p_clamped) - plastic_t;
                books_twisting[l] = keep & (over_t > 0.0) ? 1.0 : 0.0;
                double sf[3], ta[3], tb[3];
                spring_forces(springs, ax[l], ay[l], az[l], bx[l], by[l], bz[l], ncx[l], ncy[l],
                              ncz[l], dist[l], p_clamped, sf, ta, tb);
                fx[l] = keep ? fx[l] + sf[0] : fx[l];
                fy[l] = keep ? fy[l] + sf[1] : fy[l];
                fz[l] = keep ? fz[l] + sf[2] : fz[l];
                tlx[l] = keep ? ta[0] : tlx[l];
                tly[l] = keep ? ta[1] : tly[l];
                tlz[l] = keep ? ta[2] : tlz[l];
                thx[l] = keep ? tb[0] : thx[l];
                thy[l] = keep ? tb[1] : thy[l];
                thz[l] = keep ? tb[2] : thz[l];
                nix[l] = keep ? ax[l] : nix[l];
                niy[l] = keep ? ay[l] : niy[l];
                niz[l] = keep ? az[l] : niz[l];
                njx[l] = keep ? bx[l] : njx[l];
                njy[l] = keep ? by[l] : njy[l];
                njz[l] = keep ? bz[l] : njz[l];
                phi[l] = keep ? p_clamped : phi[l];
            }
        }
    }

    // History of the fast lanes.
    double* ratio_out = st.contact_ratio_sqrt.data() + b;
#pragma omp simd
    for (int l = 0; l < n; ++l) {
        ratio_out[l] = (live[l] != 0) & (slow[l] == 0) ? root[l] : ratio_out[l];
    }
    if constexpr (Frictional) {
        double* plx = st.pointer_lo_x.data() + b;
        double* ply = st.pointer_lo_y.data() + b;
        double* plz = st.pointer_lo_z.data() + b;
        double* phx = st.pointer_hi_x.data() + b;
        double* phy = st.pointer_hi_y.data() + b;
        double* phz = st.pointer_hi_z.data() + b;
        double* nmx = st.normal_x.data() + b;
        double* nmy = st.normal_y.data() + b;
        double* nmz = st.normal_z.data() + b;
        double* tw = st.twist.data() + b;
#pragma omp simd
        for (int l = 0; l < n; ++l) {
            const bool fast = (live[l] != 0) & (slow[l] == 0);
            plx[l] = fast ? nix[l] : plx[l];
            ply[l] = fast ? niy[l] : ply[l];
            plz[l] = fast ? niz[l] : plz[l];
            phx[l] = fast ? njx[l] : phx[l];
            phy[l] = fast ? njy[l] : phy[l];
            phz[l] = fast ? njz[l] : phz[l];
            nmx[l] = fast ? ncx[l] : nmx[l];
            nmy[l] = fast ? ncy[l] : nmy[l];
            nmz[l] = fast ? ncz[l] : nmz[l];
            tw[l] = fast ? phi[l] : tw[l];
        }
    }

    // Finite forces and torques of the fast lanes: x − x is 0 for a finite x and NaN for an
    // infinity or a NaN, so one subtraction tests all nine components' sum.
    alignas(64) Mask finite_lane[block_size];
    Mask any_slow_or_bad = 0.0;  // whether the lane loop at the end has work beyond the ledger
#pragma omp simd reduction(max : any_slow_or_bad)
    for (int l = 0; l < n; ++l) {
        double t = (fx[l] + fy[l]) + fz[l];
        if constexpr (Frictional) {
            t += ((tlx[l] + tly[l]) + tlz[l]) + ((thx[l] + thy[l]) + thz[l]);
        }
        finite_lane[l] = t - t == 0.0 ? 1.0 : 0.0;
        any_slow_or_bad = std::max(any_slow_or_bad, std::max(slow[l], 1.0 - finite_lane[l]));
    }
    any_slow_or_bad = std::max(any_slow_or_bad, any_clamp);

    // Every lane's outputs as the fast path computed them (zero for a slow lane; evaluate()
    // overwrites those below).
    auto store = [n](Vec3* to, const double* ax, const double* ay, const double* az) {
        double* flat = to->data();
#pragma omp simd
        for (int l = 0; l < n; ++l) {
            flat[3 * l] = ax[l];
            flat[3 * l + 1] = ay[l];
            flat[3 * l + 2] = az[l];
        }
    };
    store(out.force + b, fx, fy, fz);
    if constexpr (Frictional) {
        store(out.torque_lo + b, tlx, tly, tlz);
        store(out.torque_hi + b, thx, thy, thz);
    }

    // Slow lanes through evaluate(), and the ledger and the checks, in entry order; most
    // blocks have neither a slow lane nor a clamp nor a bad one, and only the ledger to add.
    ContactTally& tally = *out.tally;
    auto book_viscous = [&](int l) {  // E_dis,v of a fast lane
        if constexpr (Damped) {
            if (live[l] != 0) tally.dissipated[EnergyChannel::Viscous] += viscous[l];
        }
    };
    if (any_slow_or_bad == 0.0) {
        if constexpr (Damped) {
            for (int l = 0; l < n; ++l) book_viscous(l);
        }
        return;
    }
    for (int l = 0; l < n; ++l) {
        const std::size_t e = b + static_cast<std::size_t>(l);
        if (slow[l] != 0) {
            ContactState s = st.get(e);
            if constexpr (Frictional) {
                s.pointer_lo = Vec3(nix[l], niy[l], niz[l]);
                s.pointer_hi = Vec3(njx[l], njy[l], njz[l]);
            }
            PairMotion motion{Vec3(sx[l], sy[l], sz[l]), Vec3::Zero(), Vec3::Zero()};
            if constexpr (Damped) motion.velocity = Vec3(vx[l], vy[l], vz[l]);
            if constexpr (Frictional) motion.angular_velocity = Vec3(wx[l], wy[l], wz[l]);
            write_entry(out, e, evaluate_and_book(m, st, e, s, motion, dt, out), Frictional);
        } else {
            book_viscous(l);
            if constexpr (Frictional) {  // each channel in entry order, as evaluate() books
                if (clamp_lane[l] != 0) {
                    if (books_sliding[l] != 0) {
                        tally.dissipated[EnergyChannel::Sliding] += dis_sliding[l];
                    }
                    if (books_rolling[l] != 0) {
                        tally.dissipated[EnergyChannel::Rolling] += dis_rolling[l];
                    }
                    if (books_twisting[l] != 0) {
                        tally.dissipated[EnergyChannel::Twisting] += dis_twisting[l];
                    }
                }
            }
            if (*out.bad_entry < 0 && finite_lane[l] == 0.0) {
                *out.bad_entry = static_cast<std::int64_t>(e);
            }
        }
    }
}

/// Asks the caches for what the block at entry b will read at its hi particles, which lie
/// anywhere in memory (the lo particles and the entry fields are sequential, and the
/// hardware prefetcher already streams them). Issued a block ahead, the loads overlap the
/// arithmetic of the block in between; at N_tot = 1e5, where the particle arrays no longer
/// fit in cache, they were the largest cost.
template <bool Frictional, bool Damped>
[[gnu::always_inline]] inline void prefetch_hi_side(std::size_t b, std::size_t end,
                                                    const ContactPhaseInput& in) {
    const std::size_t stop = std::min(end, b + block_size);
    for (std::size_t e = b; e < stop; ++e) {
        const std::uint32_t j = in.hi[e];
        __builtin_prefetch(in.position[j].data());
        if constexpr (Frictional) __builtin_prefetch(in.angular_velocity[j].data());
        if constexpr (Damped) __builtin_prefetch(in.velocity[j].data());  // the drag's
    }
}

// In a build for the x86-64 baseline (the default, portable one) the block loops are
// compiled three times, for AVX-512, AVX2 and the baseline, and the loader picks the widest
// the CPU has: the binary runs anywhere and still uses the vector units. The clones round
// every operation alike (no FMA contraction, see cmake/dustdem_warnings.cmake), so their
// results are bitwise equal. A native build (-DDUSTDEM_NATIVE=ON) already targets its CPU and
// has no clones: a clone for a narrower target could not inline the native-target helpers
// (NormalJkr::force, ...) and would run 2x slower.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__AVX2__)
#define DUSTDEM_CONTACT_CLONES_ON 1
#define DUSTDEM_CONTACT_CLONES [[gnu::target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")]]
#else
#define DUSTDEM_CONTACT_CLONES
#endif

template <bool Frictional, bool Damped>
DUSTDEM_CONTACT_CLONES void evaluate_blocks(const ContactModel& m, ContactArrays& states,
                                            std::size_t begin, std::size_t end,
                                            const ContactPhaseInput& in,
                                            const ContactPhaseOutput& out) {
    for (std::size_t b = begin; b < end; b += block_size) {
        const int n = static_cast<int>(std::min<std::size_t>(block_size, end - b));
        prefetch_hi_side<Frictional, Damped>(b + block_size, end, in);
        evaluate_block<Frictional, Damped>(m, states, b, n, in, out);
    }
}

}  // namespace

InstructionSet instruction_set() {
    InstructionSet isa;
#if defined(__AVX512F__)
    isa.built_for = "x86-64 with AVX-512 (native build)";
#elif defined(__AVX2__)
    isa.built_for = "x86-64 with AVX2 (native build)";
#elif defined(__x86_64__)
    isa.built_for = "x86-64 baseline (portable build)";
#else
    isa.built_for = "not x86-64";
#endif
#if defined(DUSTDEM_CONTACT_CLONES_ON)
    __builtin_cpu_init();
    if (__builtin_cpu_supports("x86-64-v4")) {
        isa.contact_kernel = "x86-64-v4 (AVX-512)";
    } else if (__builtin_cpu_supports("x86-64-v3")) {
        isa.contact_kernel = "x86-64-v3 (AVX2)";
    } else {
        isa.contact_kernel = "as built";
    }
#else
    isa.contact_kernel = "as built";
#endif
    return isa;
}

void evaluate_contacts_one_by_one(const ContactModel& model, ContactArrays& states,
                                  std::size_t begin, std::size_t end, const ContactPhaseInput& in,
                                  const ContactPhaseOutput& out) {
    for (std::size_t e = begin; e < end; ++e) evaluate_one(model, states, e, in, out);
}

void evaluate_contacts(const ContactModel& model, ContactArrays& states, std::size_t begin,
                       std::size_t end, const ContactPhaseInput& in,
                       const ContactPhaseOutput& out) {
    const bool all_springs = model.sliding && model.rolling && model.twisting;
    const bool damped = model.damping.has_value();
    if (in.dt == 0.0 || !(model.is_frictionless() || all_springs)) {
        // The initial evaluation (no twist update, no drag booking) and models with only some
        // springs have no block kernel: evaluate() is their one definition.
        evaluate_contacts_one_by_one(model, states, begin, end, in, out);
    } else if (model.is_frictionless()) {
        if (damped) evaluate_blocks<false, true>(model, states, begin, end, in, out);
        else evaluate_blocks<false, false>(model, states, begin, end, in, out);
    } else {
        if (damped) evaluate_blocks<true, true>(model, states, begin, end, in, out);
        else evaluate_blocks<true, false>(model, states, begin, end, in, out);
    }
}

}  // namespace dem
