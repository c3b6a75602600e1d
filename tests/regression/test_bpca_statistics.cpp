// Regression test of the BPCA builder's statistics (physics.md §6.4): the mean radius of
// gyration r_g(N) and filling factor φ(N) over fixed seeds, against values measured once and
// stored in data/bpca_statistics.json.
//
// Regenerate the file (and review the diff) with
//   DUSTDEM_UPDATE_GOLDEN=1 ./regression_test_bpca_statistics

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/setup/bpca.hpp"

namespace dem {
namespace {

const std::filesystem::path data_file =
    std::filesystem::path(__FILE__).parent_path() / "data" / "bpca_statistics.json";

const std::vector<std::size_t> sizes = {1000, 2000, 5000, 10000, 20000};
const std::vector<std::uint64_t> seeds = {1, 2, 3, 4, 5};

// Tolerance on a 5-seed mean, in units of the stored seed-to-seed scatter σ. With the same
// binary the means reproduce bit for bit. Another compiler or CPU may round differently; one
// flipped hit/miss decision makes an aggregate diverge completely, so the new mean is then an
// independent 5-seed mean: the difference of two has standard deviation σ √(2/5) ≈ 0.63 σ,
// and 4 of those is 2.5 σ. Real errors are far larger: aiming every throw at the CM
// (physics.md §6.1 pitfall) shrinks r_g by 16 % (12–25 σ) and raises φ to ≈ 0.23.
constexpr double tolerance_in_scatter = 2.5;

struct Stat {
    double mean = 0.0;
    double scatter = 0.0;  // sample standard deviation over seeds
    std::vector<double> per_seed;
};

Stat stat_of(std::vector<double> v) {
    Stat s;
    s.per_seed = v;
    for (double x : v) s.mean += x;
    s.mean /= static_cast<double>(v.size());
    for (double x : v) s.scatter += (x - s.mean) * (x - s.mean);
    s.scatter = std::sqrt(s.scatter / static_cast<double>(v.size() - 1));
    return s;
}

struct Measured {
    std::size_t n;
    Stat r_g_over_r1;
    Stat filling_factor;
};

const std::vector<Measured>& measure() {
    static const std::vector<Measured> cached = [] {
        const MaterialConstants ice = MaterialConstants::from(Material::ice());
        const double r1 = ice.input.radius;
        std::vector<Measured> out;
        for (std::size_t n : sizes) {
            std::vector<double> rg, phi;
            for (std::uint64_t seed : seeds) {
                const BpcaAggregate a = build_bpca(n, seed, ice);
                rg.push_back(radius_of_gyration(a.positions) / r1);
                phi.push_back(filling_factor(a.positions, r1));
            }
            out.push_back({n, stat_of(rg), stat_of(phi)});
        }
        return out;
    }();
    return cached;
}

nlohmann::json to_json(const Stat& s) {
    return {{"mean", s.mean}, {"scatter", s.scatter}, {"per_seed", s.per_seed}};
}

void write_golden(const std::vector<Measured>& m) {
    nlohmann::json j;
    j["description"] =
        "BPCA statistics (physics.md 6.4): radius of gyration r_g / r1 (point particles, about the "
        "CM) and filling factor phi = N (r1/r_c)^3, r_c = sqrt(5/3) r_g; mean and sample standard "
        "deviation (scatter) over the seeds; material preset ice (bonds at 2 r1 - delta0).";
    j["seeds"] = seeds;
    j["tolerance_rule"] =
        "|mean - stored mean| <= 2.5 * stored scatter: 4 standard deviations of the difference "
        "of two independent 5-seed means (another platform may diverge chaotically).";
    for (const Measured& e : m) {
        j["entries"].push_back({{"n", e.n},
                                {"radius_of_gyration_r1", to_json(e.r_g_over_r1)},
                                {"filling_factor", to_json(e.filling_factor)}});
    }
    std::ofstream(data_file) << j.dump(2) << "\n";
}

TEST(BpcaStatistics, MatchStoredValues) {
    const std::vector<Measured> m = measure();
    if (std::getenv("DUSTDEM_UPDATE_GOLDEN") != nullptr) {
        write_golden(m);
        GTEST_SKIP() << "rewrote " << data_file;
    }
    std::ifstream in(data_file);
    ASSERT_TRUE(in) << "cannot read " << data_file;
    const nlohmann::json j = nlohmann::json::parse(in);
    ASSERT_EQ(j.at("seeds").get<std::vector<std::uint64_t>>(), seeds);
    ASSERT_EQ(j.at("entries").size(), m.size());
    for (std::size_t k = 0; k < m.size(); ++k) {
        const nlohmann::json& e = j.at("entries").at(k);
        ASSERT_EQ(e.at("n").get<std::size_t>(), m[k].n);
        const nlohmann::json& rg = e.at("radius_of_gyration_r1");
        const nlohmann::json& phi = e.at("filling_factor");
        EXPECT_NEAR(m[k].r_g_over_r1.mean, rg.at("mean").get<double>(),
                    tolerance_in_scatter * rg.at("scatter").get<double>())
            << "r_g / r1 at N = " << m[k].n;
        EXPECT_NEAR(m[k].filling_factor.mean, phi.at("mean").get<double>(),
                    tolerance_in_scatter * phi.at("scatter").get<double>())
            << "filling factor at N = " << m[k].n;
    }
}

TEST(BpcaStatistics, AreThoseOfACompactFractal) {
    // physics.md §6.4: φ ≈ 0.1–0.2 for N ~ 1e3–1e5 and r_g close to N^(1/3) (dimension ≈ 3).
    // The band for the exponent, 0.31–0.36 (dimension 2.8–3.2), is wide against its seed
    // scatter (~0.005) and excludes both a dense packing trend and a fractal of dimension 2.5.
    const std::vector<Measured> m = measure();
    for (const Measured& e : m) {
        EXPECT_GT(e.filling_factor.mean, 0.10) << "N = " << e.n;
        EXPECT_LT(e.filling_factor.mean, 0.20) << "N = " << e.n;
    }
    // least-squares slope of log r_g against log N
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (const Measured& e : m) {
        const double x = std::log(static_cast<double>(e.n));
        const double y = std::log(e.r_g_over_r1.mean);
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
    }
    const double k = static_cast<double>(m.size());
    const double slope = (k * sxy - sx * sy) / (k * sxx - sx * sx);
    EXPECT_GT(slope, 0.31) << "r_g ∝ N^" << slope;
    EXPECT_LT(slope, 0.36) << "r_g ∝ N^" << slope;
}

}  // namespace
}  // namespace dem
