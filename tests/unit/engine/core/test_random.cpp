// Unit tests of engine/core/random: golden outputs (portability), statistics of each mapping,
// sub-stream derivation.

#include <cmath>
#include <cstdint>
#include <random>

#include <gtest/gtest.h>

#include "engine/core/random.hpp"

namespace dem {
namespace {

// Statistical tests use a fixed seed, so they are deterministic; the bounds are 5 standard
// errors of the estimated moment, so a correct mapping passes for essentially any seed.
constexpr int samples = 200'000;
constexpr double five_sigma = 5.0;

double standard_error(double variance) { return std::sqrt(variance / samples); }

TEST(RandomStream, EngineIsTheStandardMt19937_64) {
    // [rand.predef]: the 10000th output of a default-constructed std::mt19937_64. Our stream's
    // portability rests on this being the same everywhere.
    std::mt19937_64 engine;
    engine.discard(9999);
    EXPECT_EQ(engine(), 9981545732273789042ULL);
}

// Golden values printed once from this implementation and committed. They pin the exact
// streams (seed derivation, engine, and every mapping) across compilers and machines; all
// mappings use only IEEE-exact arithmetic and sqrt, so they must match bit for bit.
TEST(RandomStream, RawWordsMatchGoldenValues) {
    RandomStream r(42, 0);
    EXPECT_EQ(r.next_u64(), 13313432628450287006ULL);
    EXPECT_EQ(r.next_u64(), 12180966807704768556ULL);
    EXPECT_EQ(r.next_u64(), 14322954397011019233ULL);
}

TEST(RandomStream, DerivedSeedsMatchGoldenValues) {
    EXPECT_EQ(derive_seed(42, 0), 6332618229526065668ULL);
    EXPECT_EQ(derive_seed(42, 1), 8773905803608164222ULL);
}

TEST(RandomStream, UniformMatchesGoldenValues) {
    RandomStream r(42, 0);
    EXPECT_EQ(r.uniform(), 0x1.7185a0e03fbfbp-1);
    EXPECT_EQ(r.uniform(), 0x1.5216f98c54222p-1);
    EXPECT_EQ(r.uniform(), 0x1.8d8ab6468fecp-1);
}

TEST(RandomStream, UniformIsTopFiftyThreeBitsOfTheWord) {
    RandomStream a(9, 3), b(9, 3);
    for (int i = 0; i < 100; ++i) {
        EXPECT_EQ(a.uniform(), static_cast<double>(b.next_u64() >> 11) * 0x1.0p-53);
    }
}

TEST(RandomStream, MappingsMatchGoldenValues) {
    RandomStream r(42, 7);
    const Vec3 v = r.unit_vector();
    EXPECT_EQ(v.x(), 0x1.3b88ff21f1081p-3);
    EXPECT_EQ(v.y(), 0x1.d91f0430a79afp-1);
    EXPECT_EQ(v.z(), 0x1.66347fa20f7e8p-2);
    const Quat q = r.rotation();
    EXPECT_EQ(q.w(), 0x1.41aa3af4ec9bcp-1);
    EXPECT_EQ(q.x(), 0x1.8cdf64df7798p-7);
    EXPECT_EQ(q.y(), 0x1.37c743bcba6e4p-1);
    EXPECT_EQ(q.z(), -0x1.efb5142c646fbp-2);
    const Eigen::Vector2d d = r.disk_point(2.0);
    EXPECT_EQ(d.x(), -0x1.93f9c188cb64ap+0);
    EXPECT_EQ(d.y(), 0x1.238478a9c9adcp-1);
}

TEST(RandomStream, SameSeedAndStreamGiveTheSameSequence) {
    RandomStream a(123, 4), b(123, 4);
    for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.next_u64(), b.next_u64()) << "word " << i;
}

TEST(RandomStream, NeighbouringSeedsAndStreamsDiffer) {
    const std::uint64_t first[] = {RandomStream(42, 0).next_u64(), RandomStream(42, 1).next_u64(),
                                   RandomStream(43, 0).next_u64(), RandomStream(43, 1).next_u64(),
                                   RandomStream(0, 0).next_u64(),  RandomStream(1, 0).next_u64()};
    for (std::size_t i = 0; i < std::size(first); ++i) {
        for (std::size_t j = i + 1; j < std::size(first); ++j) {
            EXPECT_NE(first[i], first[j]) << "streams " << i << " and " << j;
        }
    }
}

TEST(RandomStream, SubStreamsAreUncorrelated) {
    RandomStream a(42, 0), b(42, 1);
    double sum = 0.0;  // Σ (u_a − ½)(u_b − ½)
    for (int i = 0; i < samples; ++i) sum += (a.uniform() - 0.5) * (b.uniform() - 0.5);
    // covariance of independent U(0,1): 0, with variance (1/12)² per term
    EXPECT_NEAR(sum / samples, 0.0, five_sigma * standard_error(1.0 / 144.0))
        << "statistical: streams (42, 0) and (42, 1) look correlated";
}

TEST(RandomStream, UniformHasTheMeanAndVarianceOfU01) {
    RandomStream r(2024, 0);
    double sum = 0.0, sum2 = 0.0;
    for (int i = 0; i < samples; ++i) {
        const double u = r.uniform();
        ASSERT_GE(u, 0.0);
        ASSERT_LT(u, 1.0);
        sum += u;
        sum2 += (u - 0.5) * (u - 0.5);
    }
    // Var U = 1/12; Var (U − ½)² = 1/80 − 1/144
    EXPECT_NEAR(sum / samples, 0.5, five_sigma * standard_error(1.0 / 12.0))
        << "statistical: the mean of uniform() is off";
    EXPECT_NEAR(sum2 / samples, 1.0 / 12.0, five_sigma * standard_error(1.0 / 80.0 - 1.0 / 144.0))
        << "statistical: the variance of uniform() is off";
}

TEST(RandomStream, UnitVectorsAreUnitAndIsotropic) {
    // |v| = 1 to a few ulp: sqrt and products each round once.
    constexpr double unit_tolerance = 4.0e-16;
    RandomStream r(7, 1);
    Vec3 mean = Vec3::Zero();
    Mat3 second = Mat3::Zero();  // ⟨v vᵀ⟩, I/3 for an isotropic distribution
    for (int i = 0; i < samples; ++i) {
        const Vec3 v = r.unit_vector();
        ASSERT_NEAR(v.norm(), 1.0, unit_tolerance) << "sample " << i;
        mean += v;
        second += v * v.transpose();
    }
    mean /= samples;
    second /= samples;
    // on S²: Var v_i = 1/3, Var v_i² = 1/5 − 1/9, Var v_i v_j = 1/15 (i ≠ j)
    for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(mean[a], 0.0, five_sigma * standard_error(1.0 / 3.0))
            << "statistical: ⟨v⟩ is not 0 on axis " << a;
        for (int b = 0; b < 3; ++b) {
            const double expected = a == b ? 1.0 / 3.0 : 0.0;
            const double var = a == b ? 1.0 / 5.0 - 1.0 / 9.0 : 1.0 / 15.0;
            EXPECT_NEAR(second(a, b), expected, five_sigma * standard_error(var))
                << "statistical: ⟨v vᵀ⟩ is not I/3 at (" << a << ", " << b << ")";
        }
    }
}

TEST(RandomStream, DiskPointsAreUniformInTheDisk) {
    constexpr double radius = 3.0;
    RandomStream r(11, 2);
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    double mean_r2 = 0.0;
    for (int i = 0; i < samples; ++i) {
        const Eigen::Vector2d p = r.disk_point(radius);
        ASSERT_LE(p.norm(), radius);
        mean += p;
        mean_r2 += p.squaredNorm() / (radius * radius);
    }
    mean /= samples;
    mean_r2 /= samples;
    // uniform in the unit disk: r²/R² ~ U(0,1), so ⟨r²⟩ = R²/2; Var x = R²/4
    EXPECT_NEAR(mean.x(), 0.0, five_sigma * standard_error(radius * radius / 4.0))
        << "statistical: disk points are off-centre in x";
    EXPECT_NEAR(mean.y(), 0.0, five_sigma * standard_error(radius * radius / 4.0))
        << "statistical: disk points are off-centre in y";
    EXPECT_NEAR(mean_r2, 0.5, five_sigma * standard_error(1.0 / 12.0))
        << "statistical: disk points are not uniform in area";
}

TEST(RandomStream, RotationsAreUnitQuaternionsWithHaarMoments) {
    constexpr double unit_tolerance = 4.0e-16;  // one normalisation: a few ulp
    RandomStream r(5, 9);
    Mat3 mean = Mat3::Zero();                           // ⟨R⟩ = 0 under the Haar measure
    Eigen::Vector4d mean_q2 = Eigen::Vector4d::Zero();  // ⟨q_i²⟩ = 1/4 on S³
    for (int i = 0; i < samples; ++i) {
        const Quat q = r.rotation();
        ASSERT_NEAR(q.norm(), 1.0, unit_tolerance) << "sample " << i;
        mean += q.toRotationMatrix();
        mean_q2 += q.coeffs().cwiseProduct(q.coeffs());
    }
    mean /= samples;
    mean_q2 /= samples;
    // each entry of a Haar-random R is the component of a uniform unit vector: Var = 1/3;
    // q_i² on S³ has the Beta(1/2, 3/2) law: Var = 1/8 − 1/16
    for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) {
            EXPECT_NEAR(mean(a, b), 0.0, five_sigma * standard_error(1.0 / 3.0))
                << "statistical: ⟨R⟩ is not 0 at (" << a << ", " << b << ")";
        }
    }
    for (int i = 0; i < 4; ++i) {
        EXPECT_NEAR(mean_q2[i], 0.25, five_sigma * standard_error(1.0 / 8.0 - 1.0 / 16.0))
            << "statistical: ⟨q_i²⟩ is not 1/4 for component " << i;
    }
}

}  // namespace
}  // namespace dem
