// Closed-form checks of angle wrapping, pose composition and interpolation.
#include "common/geometry.hpp"

#include <gtest/gtest.h>

namespace mbot {
namespace {

TEST(WrapAngle, MapsIntoHalfOpenInterval) {
  EXPECT_NEAR(wrap_angle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(-kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(2 * kPi + 0.1), 0.1, 1e-12);
  EXPECT_NEAR(wrap_angle(-0.1), -0.1, 1e-12);
  EXPECT_NEAR(angle_diff(kPi - 0.1, -kPi + 0.1), -0.2, 1e-12);
}

TEST(Pose2, ComposeThenRelativeRoundTrips) {
  const Pose2 a{1.0, 2.0, 0.7}, b{-0.3, 0.4, -2.9};
  const Pose2 c = compose(a, b);
  const Pose2 r = relative(a, c);
  EXPECT_NEAR(r.x, b.x, 1e-12);
  EXPECT_NEAR(r.y, b.y, 1e-12);
  EXPECT_NEAR(r.theta, b.theta, 1e-12);
  const Pose2 q = compose(Pose2{0, 0, kPi / 2}, Pose2{1, 0, 0});
  EXPECT_NEAR(q.x, 0.0, 1e-12);
  EXPECT_NEAR(q.y, 1.0, 1e-12);
}

TEST(Interpolate, TakesShortestArcAcrossPi) {
  const Pose2 a{0, 0, kPi - 0.1}, b{1, 2, -kPi + 0.1};
  const Pose2 m = interpolate(a, 0, b, 100, 50);
  EXPECT_NEAR(m.x, 0.5, 1e-12);
  EXPECT_NEAR(m.y, 1.0, 1e-12);
  EXPECT_NEAR(std::abs(m.theta), kPi, 1e-9);
}

}  // namespace
}  // namespace mbot
