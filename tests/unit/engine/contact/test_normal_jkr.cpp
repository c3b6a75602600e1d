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
