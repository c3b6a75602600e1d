#include "engine/setup/bpca.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "engine/core/check.hpp"
#include "engine/core/errors.hpp"
#include "engine/core/random.hpp"

namespace dem {
namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();

/// h / 2r1: cells a little wider than the contact distance, so that "within 2r1 in every
/// coordinate" implies "in a neighbouring cell" with a margin far above rounding.
constexpr double cell_over_contact = 1.01;

/// A uniform grid over a box, in which each particle is listed in the 3×3×3 block of cells
/// around the cell holding its centre ("dilated" lists). Every particle is kept at least one
/// cell away from the faces, so its whole block exists.
class DilatedGrid {
public:
    explicit DilatedGrid(double cell) : h_(cell) {}

    /// True if x lies in a cell with a full 3×3×3 block inside the grid.
    bool covers(const Vec3& x) const {
        if (head_.empty()) return false;
        for (int a = 0; a < 3; ++a) {
            const double c = std::floor((x[a] - origin_[a]) / h_);
            if (!(c >= 1.0 && c <= static_cast<double>(n_[a] - 2))) return false;
        }
        return true;
    }

    /// Re-allocates the grid around the bounding box of `points` with room to grow, and lists
    /// every point again.
    void rebuild(std::span<const Vec3> points) {
        Vec3 lo = points[0], hi = points[0];
        for (const Vec3& x : points) {
            lo = lo.cwiseMin(x);
            hi = hi.cwiseMax(x);
        }
        constexpr double growth = 1.5;   // room for the aggregate to grow by this factor [1]
        constexpr double min_pad = 8.0;  // extra cells on each side, for the first particles [1]
        for (int a = 0; a < 3; ++a) {
            const double extent = hi[a] - lo[a];
            const double width = growth * extent + 2.0 * min_pad * h_;
            n_[a] = static_cast<std::int64_t>(std::ceil(width / h_)) + 2;
            origin_[a] = 0.5 * (lo[a] + hi[a]) - 0.5 * static_cast<double>(n_[a]) * h_;
        }
        head_.assign(static_cast<std::size_t>(n_[0] * n_[1] * n_[2]), -1);
        next_.clear();
        particle_.clear();
        next_.reserve(27 * points.size());
        particle_.reserve(27 * points.size());
        for (std::size_t k = 0; k < points.size(); ++k) {
            insert(static_cast<std::uint32_t>(k), points[k]);
        }
    }

    /// Lists particle k at x in the 27 cells around x's cell. Precondition: covers(x).
    void insert(std::uint32_t k, const Vec3& x) {
        const std::array<std::int64_t, 3> c = cell_of(x);
        for (std::int64_t i = c[0] - 1; i <= c[0] + 1; ++i) {
            for (std::int64_t j = c[1] - 1; j <= c[1] + 1; ++j) {
                for (std::int64_t l = c[2] - 1; l <= c[2] + 1; ++l) {
                    const std::size_t cell = linear({i, j, l});
                    next_.push_back(head_[cell]);
                    particle_.push_back(k);
                    head_[cell] = static_cast<std::int32_t>(next_.size() - 1);
                }
            }
        }
    }

    /// Calls f(k) for every particle listed in the cell of x, i.e. every particle whose cell
    /// is within one of x's cell (all particles within h of x among them).
    /// Precondition: x's cell is inside the grid.
    template <class F>
    void for_each_listed(const Vec3& x, F&& f) const {
        for (std::int32_t node = head_[linear(cell_of(x))]; node >= 0; node = next_[node]) {
            f(particle_[node]);
        }
    }

    /// Walks the cells crossed by the line p0 + t d (|d| = 1) in increasing t, calling
    /// visit(k) for the particles listed in each. Stops after the last cell or once
    /// stop(t_enter) returns true for the entry parameter of the next cell [m].
    template <class Visit, class Stop>
    void march(const Vec3& p0, const Vec3& d, Visit&& visit, Stop&& stop) const {
        // The part of the line inside the box (slab method).
        double t_lo = -infinity, t_hi = infinity;
        for (int a = 0; a < 3; ++a) {
            const double box_lo = origin_[a];
            const double box_hi = origin_[a] + static_cast<double>(n_[a]) * h_;
            if (d[a] == 0.0) {
                if (p0[a] < box_lo || p0[a] >= box_hi) return;
                continue;
            }
            const double t1 = (box_lo - p0[a]) / d[a];
            const double t2 = (box_hi - p0[a]) / d[a];
            t_lo = std::max(t_lo, std::min(t1, t2));
            t_hi = std::min(t_hi, std::max(t1, t2));
        }
        if (!(t_lo <= t_hi)) return;

        std::array<std::int64_t, 3> c{};
        std::array<std::int64_t, 3> step{};
        std::array<double, 3> t_next{};
        const Vec3 q = p0 + t_lo * d;
        for (int a = 0; a < 3; ++a) {
            const double f = std::floor((q[a] - origin_[a]) / h_);
            c[a] = std::clamp(static_cast<std::int64_t>(f), std::int64_t{0}, n_[a] - 1);
            step[a] = d[a] > 0.0 ? 1 : (d[a] < 0.0 ? -1 : 0);
            t_next[a] = boundary_parameter(p0, d, c, step, a);
        }
        double t_enter = t_lo;
        for (;;) {
            if (stop(t_enter)) return;
            for (std::int32_t node = head_[linear(c)]; node >= 0; node = next_[node]) {
                visit(particle_[node]);
            }
            int a = 0;  // the axis whose boundary comes first (lowest axis on ties)
            if (t_next[1] < t_next[a]) a = 1;
            if (t_next[2] < t_next[a]) a = 2;
            if (t_next[a] == infinity) return;
            t_enter = t_next[a];
            c[a] += step[a];
            if (c[a] < 0 || c[a] >= n_[a]) return;
            t_next[a] = boundary_parameter(p0, d, c, step, a);
        }
    }

private:
    std::array<std::int64_t, 3> cell_of(const Vec3& x) const {
        std::array<std::int64_t, 3> c{};
        for (int a = 0; a < 3; ++a) {
            c[a] = static_cast<std::int64_t>(std::floor((x[a] - origin_[a]) / h_));
        }
        return c;
    }

    std::size_t linear(const std::array<std::int64_t, 3>& c) const {
        DEM_ASSERT(
            c[0] >= 0 && c[0] < n_[0] && c[1] >= 0 && c[1] < n_[1] && c[2] >= 0 && c[2] < n_[2],
            "BPCA grid cell out of range");
        return static_cast<std::size_t>((c[0] * n_[1] + c[1]) * n_[2] + c[2]);
    }

    /// t at which the line leaves cell c through its face on axis a (∞ if d[a] = 0).
    double boundary_parameter(const Vec3& p0, const Vec3& d, const std::array<std::int64_t, 3>& c,
                              const std::array<std::int64_t, 3>& step, int a) const {
        if (step[a] == 0) return infinity;
        const std::int64_t face = step[a] > 0 ? c[a] + 1 : c[a];
        return (origin_[a] + static_cast<double>(face) * h_ - p0[a]) / d[a];
    }

    double h_;                             // cell side [m]
    Vec3 origin_ = Vec3::Zero();           // lower corner of the grid [m]
    std::array<std::int64_t, 3> n_{};      // cells per axis
    std::vector<std::int32_t> head_;       // first node of each cell's list, −1 if empty
    std::vector<std::int32_t> next_;       // next node in the same cell, −1 at the end
    std::vector<std::uint32_t> particle_;  // particle of each node
};

/// Two unit vectors completing u (|u| = 1) to a right-handed orthonormal basis.
std::pair<Vec3, Vec3> perpendicular_basis(const Vec3& u) {
    int a = 0;  // the axis least aligned with u
    if (std::abs(u[1]) < std::abs(u[a])) a = 1;
    if (std::abs(u[2]) < std::abs(u[a])) a = 2;
    const Vec3 e1 = u.cross(Vec3::Unit(a)).normalized();
    return {e1, u.cross(e1)};
}

std::string describe(const char* name, double value, const char* rule) {
    std::ostringstream os;
    os.precision(17);
    os << name << " = " << value << " is not allowed: " << rule;
    return os.str();
}

}  // namespace

BpcaAggregate build_bpca(std::size_t n, std::uint64_t seed, const MaterialConstants& material,
                         const BpcaOptions& options) {
    std::vector<std::string> problems;
    if (n == 0 || n > max_bpca_particles) {
        problems.push_back("n = " + std::to_string(n) + " is not allowed: it must lie in [1, " +
                           std::to_string(max_bpca_particles) + "]");
    }
    if (!(options.clearance >= 0.0 && options.clearance <= 1.0e-3)) {
        problems.push_back(describe("clearance", options.clearance, "it must lie in [0, 1e-3]"));
    }
    const double r1 = material.input.radius;                 // monomer radius [m]
    const double delta0 = material.equilibrium_compression;  // δ0 [m]
    if (!(std::isfinite(r1) && r1 > 0.0)) {
        problems.push_back(describe("radius", r1, "it must be finite and > 0 [m]"));
    }
    if (!(std::isfinite(delta0) && delta0 >= 0.0 && delta0 < r1)) {
        problems.push_back(
            describe("equilibrium_compression", delta0, "it must be finite and in [0, r1) [m]"));
    }
    if (!problems.empty()) {
        std::string msg = "invalid BPCA build:";
        for (const auto& p : problems) msg += "\n  " + p;
        throw ConfigError(msg);
    }

    const double D = 2.0 * r1;       // contact distance [m]
    const double bond = D - delta0;  // equilibrium bond length 2r1 − δ0 [m]
    const double D_reject = D * (1.0 + options.clearance);  // closest allowed non-bond [m]
    const double h = cell_over_contact * D_reject;          // grid cell side [m]

    BpcaAggregate out;
    out.positions.reserve(n);
    out.bonds.reserve(n - 1);
    out.approach_directions.reserve(n);
    out.positions.push_back(Vec3::Zero());
    out.approach_directions.push_back(Vec3::Zero());

    RandomStream random(seed, 0);
    DilatedGrid grid(h);
    grid.rebuild(out.positions);

    Vec3 sum = Vec3::Zero();    // Σ x_k in index order [m]
    Vec3 c_ref = Vec3::Zero();  // reference point of the enclosing-radius bound [m]
    double R_ref = 0.0;         // max_k |x_k − c_ref| [m]

    while (out.positions.size() < n) {
        const auto k = static_cast<std::uint32_t>(out.positions.size());
        const Vec3 c = sum / static_cast<double>(k);  // current centre of mass [m]
        if ((c - c_ref).norm() > 0.05 * (R_ref + D)) {
            c_ref = c;
            R_ref = 0.0;
            for (const Vec3& x : out.positions) R_ref = std::max(R_ref, (x - c).norm());
        }
        const double R_b = R_ref + (c - c_ref).norm();  // ≥ R_enc [m]

        ++out.throws;
        const Vec3 u = random.unit_vector();  // û: the particle comes from +∞ û [1]
        const auto [e1, e2] = perpendicular_basis(u);
        const Eigen::Vector2d disk = random.disk_point(R_b + D);
        const Vec3 p0 = c + disk[0] * e1 + disk[1] * e2;  // impact point [m]
        const Vec3 d = -u;                                // direction of motion [1]

        // First touch: the smallest t with |p0 + t d − x_j| = 2r1 (ties: lowest index).
        double t_best = infinity;
        std::uint32_t partner = 0;
        grid.march(
            p0, d,
            [&](std::uint32_t j) {
                const Vec3 w = p0 - out.positions[j];
                const double b = w.dot(d);
                const Vec3 w_perp = w - b * d;  // offset of x_j from the line, negated [m]
                const double rho2 = w_perp.squaredNorm();
                if (rho2 >= D * D) return;
                const double t = -b - std::sqrt(D * D - rho2);
                if (t < t_best || (t == t_best && j < partner)) {
                    t_best = t;
                    partner = j;
                }
            },
            [&](double t_enter) { return t_enter > t_best + h; });
        if (t_best == infinity) continue;  // miss

        const Vec3& x_p = out.positions[partner];
        const Vec3 normal = (p0 + t_best * d - x_p).normalized();  // contact normal [1]
        const Vec3 x_new = x_p + bond * normal;

        bool clear = true;
        grid.for_each_listed(x_new, [&](std::uint32_t j) {
            if (j != partner && (x_new - out.positions[j]).squaredNorm() < D_reject * D_reject) {
                clear = false;
            }
        });
        if (!clear) {
            ++out.rejections;
            continue;
        }

        out.positions.push_back(x_new);
        out.bonds.emplace_back(k, partner);
        out.approach_directions.push_back(u);
        sum += x_new;
        R_ref = std::max(R_ref, (x_new - c_ref).norm());
        if (grid.covers(x_new)) {
            grid.insert(k, x_new);
        } else {
            grid.rebuild(out.positions);
        }
    }

    const Vec3 cm = sum / static_cast<double>(n);
    for (Vec3& x : out.positions) x -= cm;
    return out;
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> bonded_pairs(std::span<const Vec3> positions,
                                                                  double max_distance) {
    DEM_CHECK(std::isfinite(max_distance) && max_distance > 0.0,
              "bonded_pairs: max_distance = " + std::to_string(max_distance) + " m must be > 0");
    DEM_CHECK(positions.size() <= std::numeric_limits<std::uint32_t>::max(),
              "bonded_pairs: too many positions for 32-bit indices");
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
    if (positions.empty()) return pairs;

    // Sort particles by integer cell (side max_distance), then look up the 27 neighbours of
    // each particle's cell by binary search: O(N log N), no dense grid.
    using Cell = std::array<std::int64_t, 3>;
    Vec3 lo = positions[0];
    for (const Vec3& x : positions) lo = lo.cwiseMin(x);
    std::vector<std::pair<Cell, std::uint32_t>> sorted(positions.size());
    for (std::size_t k = 0; k < positions.size(); ++k) {
        Cell c{};
        for (int a = 0; a < 3; ++a) {
            c[a] = static_cast<std::int64_t>(std::floor((positions[k][a] - lo[a]) / max_distance));
        }
        sorted[k] = {c, static_cast<std::uint32_t>(k)};
    }
    std::sort(sorted.begin(), sorted.end());

    const double d2 = max_distance * max_distance;  // [m^2]
    for (const auto& [c, i] : sorted) {
        for (std::int64_t dx = -1; dx <= 1; ++dx) {
            for (std::int64_t dy = -1; dy <= 1; ++dy) {
                for (std::int64_t dz = -1; dz <= 1; ++dz) {
                    const Cell nb{c[0] + dx, c[1] + dy, c[2] + dz};
                    auto it = std::lower_bound(sorted.begin(), sorted.end(), nb,
                                               [](const std::pair<Cell, std::uint32_t>& e,
                                                  const Cell& key) { return e.first < key; });
                    for (; it != sorted.end() && it->first == nb; ++it) {
                        const std::uint32_t j = it->second;
                        if (j > i && (positions[i] - positions[j]).squaredNorm() <= d2) {
                            pairs.emplace_back(i, j);
                        }
                    }
                }
            }
        }
    }
    std::sort(pairs.begin(), pairs.end());
    return pairs;
}

Vec3 centre_of_mass(std::span<const Vec3> positions) {
    DEM_CHECK(!positions.empty(), "centre_of_mass of an empty set of positions");
    Vec3 sum = Vec3::Zero();
    for (const Vec3& x : positions) sum += x;
    return sum / static_cast<double>(positions.size());
}

double radius_of_gyration(std::span<const Vec3> positions) {
    const Vec3 cm = centre_of_mass(positions);
    double sum = 0.0;  // Σ |x_k − x_cm|² [m^2]
    for (const Vec3& x : positions) sum += (x - cm).squaredNorm();
    return std::sqrt(sum / static_cast<double>(positions.size()));
}

double characteristic_radius(std::span<const Vec3> positions) {
    return std::sqrt(5.0 / 3.0) * radius_of_gyration(positions);
}

double filling_factor(std::span<const Vec3> positions, double monomer_radius) {
    DEM_CHECK(monomer_radius > 0.0, "filling_factor: monomer_radius must be > 0");
    const double r_c = characteristic_radius(positions);  // [m]
    DEM_CHECK(r_c > 0.0, "filling_factor: r_c = 0 (fewer than two distinct positions)");
    const double ratio = monomer_radius / r_c;  // r1/r_c [1]
    return static_cast<double>(positions.size()) * ratio * ratio * ratio;
}

}  // namespace dem
