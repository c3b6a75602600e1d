// JKR inversion, force and potential at the points of physics.md §2.3–§2.5.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/contact/normal_jkr.hpp"

namespace dem {
namespace {

// physics.md tables give 6 significant digits.
constexpr double table_abs = 2e-6;

const NormalJkr jkr = NormalJkr::from(MaterialConstants::from(Material::ice()));
const double q_min = -std::cbrt(9.0 / 16.0);

TEST(NormalJkr, ContactRadiusInversionMatchesReferenceTable) {
    const struct {
        double q, x;
    } table[] = {{q_min, 0.550321}, {-0.8, 0.616049}, {-0.5, 0.765750}, {0.0, 0.873580},
                 {0.5, 0.944695},   {1.0, 1.0},       {2.0, 1.085931},  {5.0, 1.258113},
                 {20.0, 1.670113},  {100.0, 2.431506}};
    for (const auto& row : table) {
        EXPECT_NEAR(NormalJkr::sqrt_contact_ratio(row.q), row.x, table_abs) << "q = " << row.q;
    }
}

TEST(Regression, InversionIsFiniteAtAndJustAboveTheBreakingPoint) {
    // A cube root rounded differently from std::cbrt made −2y + 4/(3s) a tiny negative number
    // at q_min, and the contact force NaN, in a BPCA run (found while optimising).
    for (double q = q_min; q < q_min + 1e-9; q = std::nextafter(q, 1.0) + 1e-13) {
        const double x = NormalJkr::sqrt_contact_ratio(q);
        ASSERT_TRUE(std::isfinite(x)) << "q = " << q;
        ASSERT_NEAR(x, 0.550321, 1e-4) << "q = " << q;
    }
    EXPECT_TRUE(std::isfinite(NormalJkr::sqrt_contact_ratio(q_min * (1 + 1e-15)))) << "below q_min";
}

TEST(NormalJkr, CubeRootAgreesWithTheLibraryToAFewUlps) {
    for (double x = -5.0; x < 5.0; x += 0.0137) {
        EXPECT_NEAR(detail::cube_root(x), std::cbrt(x), 1e-15 * std::abs(std::cbrt(x))) << x;
    }
    EXPECT_EQ(detail::cube_root(0.0), 0.0);
    EXPECT_NEAR(detail::cube_root(1e-300), 1e-100, 1e-115);
}

TEST(NormalJkr, InversionSolvesTheQuarticToRoundOff) {
    // 3x⁴ − 2x − q = 0 residual; 1e-12 is a few ulps of the largest term at q = 100.
    for (double q = q_min; q < 100.0; q += 0.37) {
        const double x = NormalJkr::sqrt_contact_ratio(q);
        EXPECT_NEAR(3 * x * x * x * x - 2 * x - q, 0.0, 1e-12 * std::max(1.0, std::abs(q)))
            << "q = " << q;
    }
}

/// Error of a root x of 3x⁴ − 2x − q, relative to x, estimated as |f(x)| / (f′(x) x) with
/// f evaluated in long double (x86 80-bit: its own rounding is ~1e-19, far below a double's ulp).
double root_error(double q, double x) {
    const long double xl = x;
    const long double f = 3.0L * xl * xl * xl * xl - 2.0L * xl - static_cast<long double>(q);
    const long double slope = 12.0L * xl * xl * xl - 2.0L;
    return static_cast<double>(std::fabs(f / (slope * xl)));
}

TEST(NormalJkr, WarmStartedNewtonIsExactToAnUlpFromAnyNearbyStart) {
    // The step loop starts Newton from the last step's root. Starts from roots at q ± dq
    // (dq up to 0.5, far more than a contact moves in one step at 100 m/s) and from x = 1
    // must land on the root to round-off: 2.3e-16 relative is about one ulp of x (the bound
    // C Δx² of normal_jkr.hpp is 2e-17, plus the last step's own rounding), and so agree
    // with the polished closed form to well within the 1e-13 physics.md §2.3 quotes.
    if (sizeof(long double) <= sizeof(double)) GTEST_SKIP() << "long double is no wider than double here";
    // Below newton_q_min the closed form answers (next test).
    for (double q = NormalJkr::newton_q_min; q < 100.0; q += 0.0173) {
        const double closed = NormalJkr::sqrt_contact_ratio(q);
        for (const double dq : {-0.5, -1e-2, -1e-5, 0.0, 1e-5, 1e-2, 0.5}) {
            const double start = NormalJkr::sqrt_contact_ratio(std::max(q_min, q + dq));
            const double x = NormalJkr::sqrt_contact_ratio_from(q, start);
            ASSERT_LE(root_error(q, x), 2.3e-16) << "q = " << q << ", start from q + " << dq;
            ASSERT_NEAR(x, closed, 1e-13 * closed) << "q = " << q << ", start from q + " << dq;
        }
        const double from_one = NormalJkr::sqrt_contact_ratio_from(q, 1.0);
        ASSERT_LE(root_error(q, from_one), 2.3e-16) << "q = " << q << ", start from x = 1";
    }
}

TEST(Regression, InversionIsExactToAnUlpNearFirstTouchAndAtLargeCompression) {
    // The closed form as written loses digits where its terms cancel: 1/36 − √Δ near q = 0
    // (relative error ~6e-7 at q ~ 1e-6, i.e. at every contact creation) and −2y + 4/(3s)
    // at large q (2e-14 at q = 20). Found while adding the Newton path; the polish fixes it.
    if (sizeof(long double) <= sizeof(double)) GTEST_SKIP() << "long double is no wider than double here";
    double closed_worst = 0.0;
    for (double a = 1e-12; a < 1e3; a *= 1.07) {
        for (const double q : {a, -std::min(a, 0.75)}) {
            const double x = NormalJkr::sqrt_contact_ratio(q);
            ASSERT_LE(root_error(q, x), 2.3e-16) << "q = " << q;
            closed_worst = std::max(closed_worst, root_error(q, NormalJkr::closed_form_sqrt_contact_ratio(q)));
        }
    }
    // The defect this pins is real: the unpolished closed form is far off somewhere.
    EXPECT_GT(closed_worst, 1e-10);
}

TEST(NormalJkr, WarmStartedNewtonFallsBackWhereNewtonIsUnsafe) {
    // From a start at or below the turning point x = 6^(-1/3) (the root's wrong side, or the
    // unset 0 of a fresh state) or too far away to converge in newton_max_steps, the
    // polished closed form answers, exact to an ulp as above; below newton_q_min (f′ → 0)
    // the closed form answers unchanged.
    if (sizeof(long double) <= sizeof(double)) GTEST_SKIP() << "long double is no wider than double here";
    const double x_turn = std::cbrt(1.0 / 6.0);
    for (const double q : {-0.75, -0.5, 0.0, 3.0, 50.0}) {
        for (const double start : {0.0, 0.3, x_turn, 1e6}) {
            EXPECT_LE(root_error(q, NormalJkr::sqrt_contact_ratio_from(q, start)), 2.3e-16)
                << "q = " << q << ", start " << start;
        }
    }
    for (const double q : {q_min, -0.8, -0.76}) {
        for (const double start : {0.0, x_turn, 0.7, 1.0}) {
            EXPECT_EQ(NormalJkr::sqrt_contact_ratio_from(q, start), NormalJkr::sqrt_contact_ratio(q))
                << "q = " << q << ", start " << start;
        }
    }
}

TEST(NormalJkr, NewtonStartAtCreationIsTheRootAtFirstTouch) {
    // 3x⁴ = 2x at q = 0, so x = (2/3)^(1/3); the constant is written to 16 digits.
    EXPECT_NEAR(NormalJkr::sqrt_contact_ratio_at_touch(), std::cbrt(2.0 / 3.0), 2e-16);
}

TEST(NormalJkr, ForceAtEquilibriumCreationMaximumAttractionAndBreaking) {
    const double F_c = jkr.pull_off_force;  // [N]
    EXPECT_NEAR(jkr.force(jkr.sqrt_contact_ratio_at(jkr.compression0)), 0.0, 1e-12 * F_c);
    EXPECT_NEAR(jkr.force(jkr.sqrt_contact_ratio_at(0.0)), -8.0 / 9.0 * F_c, 1e-12 * F_c);
    EXPECT_NEAR(jkr.force(jkr.sqrt_contact_ratio_at(-jkr.critical_compression)), -5.0 / 9.0 * F_c,
                1e-9 * F_c);
    // Maximum attraction −F_c at δ = −0.4807 δ_c (physics.md §2.4, 4 digits given).
    const double delta_max = -0.4807 * jkr.critical_compression;
    EXPECT_NEAR(jkr.force(jkr.sqrt_contact_ratio_at(delta_max)), -F_c, 1e-6 * F_c);
    for (double f = -1.0; f <= 1.0; f += 0.01) {
        const double x = jkr.sqrt_contact_ratio_at(f * jkr.critical_compression);
        EXPECT_GE(jkr.force(x), -F_c * (1 + 1e-12)) << "the attraction never exceeds F_c";
    }
}

TEST(NormalJkr, PotentialAtEquilibriumCreationAndBreaking) {
    const double unit = jkr.pull_off_force * jkr.critical_compression;  // F_c δ_c [J]
    EXPECT_NEAR(jkr.potential(jkr.sqrt_contact_ratio_at(jkr.compression0)) / unit, -1.45370, 1e-5);
    EXPECT_NEAR(jkr.potential(jkr.sqrt_contact_ratio_at(0.0)) / unit, -0.846614, 1e-6);
    EXPECT_NEAR(jkr.breaking_potential() / unit, 4.0 / 45.0, 1e-9);
    const auto c = MaterialConstants::from(Material::ice());
    EXPECT_NEAR(jkr.breaking_potential() - jkr.potential(jkr.sqrt_contact_ratio_at(jkr.compression0)),
                c.breaking_energy, 1e-9 * c.breaking_energy);
}

TEST(NormalJkr, ForceIsTheDerivativeOfThePotential) {
    // Central difference with h = 1e-5 δ0: truncation O(h²) ≈ 1e-10 relative.
    const double h = 1e-5 * jkr.compression0;
    for (double q = -0.8; q < 10.0; q += 0.3) {
        const double delta = q * jkr.compression0;
        const double dU = (jkr.potential(jkr.sqrt_contact_ratio_at(delta + h)) -
                           jkr.potential(jkr.sqrt_contact_ratio_at(delta - h))) / (2 * h);
        EXPECT_NEAR(dU, jkr.force(jkr.sqrt_contact_ratio_at(delta)), 1e-6 * jkr.pull_off_force)
            << "q = " << q;
    }
}

TEST(NormalJkr, LinearStiffnessAtEquilibrium) {
    // physics.md §2.4: k_n = 6 F_c/(5 δ0) = 55.42 N/m.
    const double h = 1e-6 * jkr.compression0;
    const double k = (jkr.force(jkr.sqrt_contact_ratio_at(jkr.compression0 + h)) -
                      jkr.force(jkr.sqrt_contact_ratio_at(jkr.compression0 - h))) / (2 * h);
    EXPECT_NEAR(k, 6.0 * jkr.pull_off_force / (5.0 * jkr.compression0), 1e-6 * k);
    EXPECT_NEAR(k, 55.42, 0.01);
}

}  // namespace
}  // namespace dem
