// Path follower on an ideal unicycle: RTR reaches every waypoint and heading, the smooth controller
// does not stop at intermediate waypoints, empty paths stop, bad options are rejected.
#include "motion_controller/path_follower.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mbot::control {
namespace {

struct Unicycle {
  Pose2 p;
  void step(const Command& c, double dt) {
    p.x += c.v * dt * std::cos(p.theta);
    p.y += c.v * dt * std::sin(p.theta);
    p.theta = wrap_angle(p.theta + c.w * dt);
  }
};

TEST(Rtr, DrivesASquareAndEndsAtTheFinalHeading) {
  PathFollower f;
  f.set_path({{1, 0, kPi / 2}, {1, 1, kPi}, {0, 1, -kPi / 2}, {0, 0, 0}});
  Unicycle u;
  double max_off = 0;
  for (int i = 0; i < 20000 && !f.done(); ++i) {
    const auto c = f.update(u.p);
    EXPECT_LE(std::abs(c.v), f.options().max_v + 1e-9);
    EXPECT_LE(std::abs(c.w), f.options().max_w + 1e-9);
    u.step(c, 0.01);
    max_off = std::max(
        max_off,
        distance_to_path({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 0}}, u.p.x, u.p.y));
  }
  ASSERT_TRUE(f.done());
  EXPECT_LT(std::hypot(u.p.x, u.p.y), 0.025);
  EXPECT_LT(std::abs(u.p.theta), 0.04);
  EXPECT_LT(max_off, 0.03);
}

TEST(Rtr, TurnsInPlaceBeforeDriving) {
  PathFollower f;
  f.set_path({{0, 1, kPi / 2}});
  const auto c = f.update({0, 0, 0});
  EXPECT_EQ(c.v, 0.0);
  EXPECT_GT(c.w, 0.0);
  EXPECT_EQ(f.phase(), Phase::kTurn);
}

TEST(Smooth, KeepsMovingThroughIntermediateWaypoints) {
  FollowerOptions o;
  o.mode = Mode::kSmooth;
  PathFollower f(o);
  std::vector<Pose2> path;
  for (int i = 1; i <= 10; ++i) path.push_back({0.2 * i, 0.0, 0.0});
  f.set_path(path);
  Unicycle u;
  double min_v_mid = 1e9;
  for (int i = 0; i < 5000 && !f.done(); ++i) {
    const auto c = f.update(u.p);
    if (u.p.x > 0.3 && u.p.x < 1.5) min_v_mid = std::min(min_v_mid, c.v);
    u.step(c, 0.01);
  }
  EXPECT_TRUE(f.done());
  EXPECT_GT(min_v_mid, 0.2);  // never stopped in the middle
  EXPECT_NEAR(u.p.x, 2.0, 0.025);
}

TEST(PathFollower, SaysWhereItSteers) {
  FollowerOptions o;
  PathFollower rtr(o);
  EXPECT_FALSE(rtr.target());  // idle
  rtr.set_path({{1, 0, 0}, {1, 1, 0}});
  rtr.update({0, 0, 0});
  ASSERT_TRUE(rtr.target());
  EXPECT_DOUBLE_EQ(rtr.target()->x, 1.0);  // the waypoint it drives to
  EXPECT_DOUBLE_EQ(rtr.target()->y, 0.0);
  o.mode = Mode::kSmooth;
  o.lookahead = 0.25;
  PathFollower smooth(o);
  smooth.set_path({{0, 0, 0}, {2, 0, 0}, {2, 2, 0}});
  smooth.update({0.5, 0.0, 0.0});
  ASSERT_TRUE(smooth.target());
  EXPECT_NEAR(smooth.target()->x, 0.75, 1e-9);  // the lookahead point
  smooth.set_path({});
  EXPECT_FALSE(smooth.target());
}

TEST(PathFollower, EmptyPathStops) {
  PathFollower f;
  f.set_path({{1, 0, 0}});
  EXPECT_FALSE(f.done());
  f.set_path({});
  const auto c = f.update({0, 0, 0});
  EXPECT_EQ(c.v, 0.0);
  EXPECT_EQ(c.w, 0.0);
  EXPECT_TRUE(f.done());
}

TEST(FollowerOptions, RejectsNonPositiveGains) {
  FollowerOptions o;
  o.kp_turn = 0;
  EXPECT_THROW(PathFollower{o}, std::invalid_argument);
  o = {};
  o.max_v = NAN;
  EXPECT_THROW(PathFollower{o}, std::invalid_argument);
}

TEST(PoseSource, PrefersFreshSlamAndCarriesOdometryThroughTheCorrection) {
  PoseSource s(0.5, 0.5);
  s.on_odometry({1, 0, 0}, 0);
  s.on_slam({2, 1, 0}, 0);  // map = odom + (1, 1)
  s.on_odometry({1.5, 0, 0}, 100'000);
  Pose2 p;
  ASSERT_TRUE(s.pose(100'000, p));
  EXPECT_NEAR(p.x, 2.5, 1e-9);
  EXPECT_NEAR(p.y, 1.0, 1e-9);
  EXPECT_FALSE(s.pose(2'000'000, p));  // odometry stale: no pose, the controller stops
}

}  // namespace
}  // namespace mbot::control
