// The pointer rotation of the step loop (engine/integrate/velocity_verlet.hpp, physics.md §5.2).
#include <gtest/gtest.h>

#include <cmath>

#include "engine/integrate/velocity_verlet.hpp"

namespace dem {
namespace {

TEST(CayleyRotate, KeepsLengthToRoundOff) {
    // Orthogonal by construction: |R n| = |n| to a few ulps even for a large turn.
    const Vec3 n = Vec3(0.3, -0.5, 0.8).normalized();
    for (const double t : {1e-6, 1e-3, 1e-1, 1.0}) {
        const Vec3 r = cayley_rotate(t * Vec3(0.2, 0.9, -0.4).normalized(), n);
        EXPECT_NEAR(r.norm(), 1.0, 4e-16) << "|θ| = " << t;
    }
}

TEST(CayleyRotate, AgreesWithTheExactRotationToThirdOrder) {
    // Cayley and exp([θ]×) turn n by angles 2 atan(|θ|/2) and |θ| about the same axis, so
    // they differ by |θ|³/12 (to leading order) times the component of n across the axis.
    const Vec3 axis = Vec3(0.2, 0.9, -0.4).normalized();
    const Vec3 n = Vec3(0.3, -0.5, 0.8).normalized();
    const double across = axis.cross(n).norm();
    for (const double t : {1e-3, 1e-2, 1e-1}) {
        const Vec3 theta = t * axis;
        const double diff = (cayley_rotate(theta, n) - rotation_matrix(theta) * n).norm();
        const double expected = t * t * t / 12.0 * across;
        // 1 % covers the next order (|θ|⁵ terms, relative |θ|² ≤ 1e-2) and round-off at 1e-3
        // (diff ≈ 7e-11, round-off ≈ 1e-16).
        EXPECT_NEAR(diff, expected, 1e-2 * expected) << "|θ| = " << t;
    }
}

TEST(CayleyRotate, IsTheIdentityForNoTurn) {
    const Vec3 n = Vec3(0.3, -0.5, 0.8).normalized();
    EXPECT_EQ(cayley_rotate(Vec3::Zero(), n), n);
}

}  // namespace
}  // namespace dem
