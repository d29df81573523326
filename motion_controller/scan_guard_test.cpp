// The lidar guard: the speed toward a wall falls to 0 `margin` before the body would touch it,
// also once the wall is inside the lidar's blind zone; walls beside the body's band, behind it
// or beyond braking distance leave the command alone; bad input and options.
#include "motion_controller/scan_guard.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace mbot::control {
namespace {

// A scan of 360 beams (RPLidar convention: world angle = heading - beam angle) of a robot at
// `at` seeing an infinite wall x = wall_x (world frame) and nothing else; ranges beyond 12 m or
// below the lidar's minimum range return 0 (no echo), as the driver reports them.
LaserScan wall_scan(const Pose2& at, double wall_x, int64_t utime, double min_range = 0.15) {
  LaserScan s;
  s.utime = utime;
  for (int i = 0; i < 360; ++i) {
    const double beam = i * 2 * kPi / 360, world = at.theta - beam;
    double r = 0;
    if (std::cos(world) > 1e-6) r = (wall_x - at.x) / std::cos(world);
    if (r > 12.0 || r < min_range) r = 0;
    s.ranges.push_back(static_cast<float>(r));
    s.thetas.push_back(static_cast<float>(beam));
  }
  return s;
}

TEST(ScanGuard, TheSpeedTowardAWallFallsToZeroAMarginBeforeTheBodyTouchesIt) {
  GuardOptions o;  // radius 0.1, margin 0.02
  ScanGuard g(o);
  g.on_odometry(0, {0, 0, 0});
  g.on_scan(wall_scan({0, 0, 0}, 1.0, 0));
  EXPECT_NEAR(g.free_distance(true), 0.9, 0.01);
  EXPECT_DOUBLE_EQ(g.cap_v(0.3), 0.3);  // far: nothing changes
  EXPECT_DOUBLE_EQ(g.cap_v(-0.2), -0.2);
  EXPECT_DOUBLE_EQ(g.cap_v(0.0), 0.0);
  double last_cap = 1.0;
  for (double x = 0.5; x <= 0.9; x += 0.01) {  // drive up to the wall, a scan every 2 cm
    const int64_t t = static_cast<int64_t>(x * 1e7);
    g.on_odometry(t, {x, 0, 0});
    if (static_cast<int>(std::lround(x * 100)) % 2 == 0) g.on_scan(wall_scan({x, 0, 0}, 1.0, t));
    const double cap = g.cap_v(0.3);
    EXPECT_LE(cap, last_cap + 1e-12) << "at x = " << x;
    last_cap = cap;
    const double gap = 1.0 - x - o.radius;
    if (gap <= o.margin + 1e-9) {
      EXPECT_EQ(cap, 0.0) << "at x = " << x;
    }
    if (gap > 0.2) {
      EXPECT_DOUBLE_EQ(cap, 0.3) << "at x = " << x;
    }
    // it can always stop in the room left
    EXPECT_LE(cap * o.latency_s + cap * cap / (2 * o.decel), std::max(0.0, gap - o.margin) + 1e-6);
    EXPECT_LT(g.cap_v(-0.3), -0.29);  // backing away is never held back
  }
}

TEST(ScanGuard, AWallInsideTheBlindZoneIsRemembered) {
  ScanGuard g;
  g.on_odometry(0, {0, 0, 0});
  g.on_scan(wall_scan({0, 0, 0}, 0.3, 0));  // seen at 0.3 m
  // the robot creeps to 0.11 m from the wall: later scans see nothing ahead (below 0.15 m)
  for (int k = 1; k <= 19; ++k) {
    const double x = 0.01 * k;
    g.on_odometry(k * 100'000, {x, 0, 0});
    g.on_scan(wall_scan({x, 0, 0}, 0.3, k * 100'000));
  }
  EXPECT_NEAR(g.free_distance(true), 0.3 - 0.19 - 0.1, 0.005);
  EXPECT_EQ(g.cap_v(0.1), 0.0);
  EXPECT_GT(g.points(), 0u);
  // and it stays remembered while the robot stands there, scan after scan
  for (int k = 20; k < 60; ++k) {
    g.on_odometry(k * 100'000, {0.19, 0, 0});
    g.on_scan(wall_scan({0.19, 0, 0}, 0.3, k * 100'000));
  }
  EXPECT_EQ(g.cap_v(0.1), 0.0);
}

TEST(ScanGuard, WallsBesideTheBodysBandOrBehindItLeaveTheSpeedAlone) {
  ScanGuard g;
  g.on_odometry(0, {0, 0, kPi / 2});  // facing +y, the wall x = 0.11 runs alongside, 1 cm off
  g.on_scan(wall_scan({0, 0, kPi / 2}, 0.11, 0, 0.0));
  EXPECT_TRUE(std::isinf(g.free_distance(true)));
  EXPECT_DOUBLE_EQ(g.cap_v(0.3), 0.3);
  ScanGuard behind;  // facing -x, the wall x = 0.15 is 5 cm behind the body
  behind.on_odometry(0, {0, 0, kPi});
  behind.on_scan(wall_scan({0, 0, kPi}, 0.15, 0, 0.0));
  EXPECT_DOUBLE_EQ(behind.cap_v(0.3), 0.3);
  EXPECT_NEAR(behind.free_distance(false), 0.05, 1e-3);
  EXPECT_GT(behind.cap_v(-0.3), -0.2);  // backing toward it is capped
}

TEST(ScanGuard, BeamsArePlacedFromTheOdometryAtTheirOwnTimes) {
  // The robot drives 0.1 m during the scan; a beam measured at its start saw the wall from x = 0.
  ScanGuard g;
  g.on_odometry(0, {0, 0, 0});
  g.on_odometry(100'000, {0.1, 0, 0});
  LaserScan s;
  s.utime = 0;
  s.ranges = {0.6f};
  s.thetas = {0.0f};
  s.times = {0};
  g.on_scan(s);
  EXPECT_NEAR(g.free_distance(true), 0.6 - 0.1 - 0.1, 1e-6);
}

TEST(ScanGuard, BadInputIsIgnoredAndBadOptionsRefused) {
  ScanGuard g;
  LaserScan s;
  s.ranges = {NAN, INFINITY, -1.0f, 0.3f};
  s.thetas = {0.0f, 0.0f, 0.0f, NAN};
  g.on_scan(s);  // before any odometry: nothing to place it by
  EXPECT_EQ(g.points(), 0u);
  g.on_odometry(0, {0, 0, 0});
  g.on_scan(s);
  EXPECT_EQ(g.points(), 0u);
  EXPECT_DOUBLE_EQ(g.cap_v(0.3), 0.3);
  GuardOptions off;
  off.enabled = false;
  ScanGuard disabled(off);
  disabled.on_odometry(0, {0, 0, 0});
  disabled.on_scan(wall_scan({0, 0, 0}, 0.2, 0, 0.0));
  EXPECT_DOUBLE_EQ(disabled.cap_v(0.3), 0.3);
  for (auto bad : {&GuardOptions::radius, &GuardOptions::decel}) {
    GuardOptions o;
    o.*bad = 0.0;
    EXPECT_THROW(ScanGuard{o}, std::invalid_argument);
  }
  GuardOptions sign;
  sign.angle_sign = 0.5;
  EXPECT_THROW(ScanGuard{sign}, std::invalid_argument);
}

}  // namespace
}  // namespace mbot::control
