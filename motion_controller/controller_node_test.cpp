// The controller process's logic (controller_node.hpp): when a path starts, stopping on stale
// odometry once, an empty path stops at once, the lidar guard holds it short of a wall.
#include "motion_controller/controller_node.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mbot::control {
namespace {

TEST(ControllerNode, APathStartsAtTheFirstOdometryAfterItsStamp) {
  ControllerNode n{FollowerOptions{}};
  EXPECT_FALSE(n.on_path({{1.0, 0, 0}}, 20'000));
  const Command before = n.on_odometry(10'000, Pose2{});  // older than the path
  EXPECT_EQ(before.v, 0.0);
  EXPECT_EQ(before.w, 0.0);
  const Command after = n.on_odometry(30'000, Pose2{});
  EXPECT_GT(after.v, 0.0);  // facing the waypoint: drives
}

TEST(ControllerNode, TheSameOdometryAgainIsNotASecondStep) {
  // the simulator resends a tick while a participant is slow to acknowledge it; the run must
  // be the one without the resend
  ControllerNode once{FollowerOptions{}}, twice{FollowerOptions{}};
  for (auto* n : {&once, &twice}) n->on_path({{1.0, 0.5, 0}}, 0);  // a turn, then a drive
  Pose2 at;
  for (int64_t t = 10'000; t <= 600'000; t += 10'000) {
    const Command a = once.on_odometry(t, at);
    const Command b = twice.on_odometry(t, at);
    const Command again = twice.on_odometry(t, at);  // the repeat gets the same command
    ASSERT_EQ(a.v, b.v) << t;
    ASSERT_EQ(a.w, b.w) << t;
    ASSERT_EQ(again.v, b.v) << t;
    ASSERT_EQ(again.w, b.w) << t;
    at.theta += a.w * 0.01;  // the robot turns as commanded
    at.x += a.v * 0.01 * std::cos(at.theta), at.y += a.v * 0.01 * std::sin(at.theta);
  }
  EXPECT_NE(once.on_odometry(610'000, at).w, 0.0);  // still turning or driving: a real test
}

TEST(ControllerNode, StaleOdometryStopsOnceAndAnEmptyPathStopsAtOnce) {
  FollowerOptions o;
  o.stale_timeout_s = 0.5;
  ControllerNode n(o);
  n.on_path({{1.0, 0, 0}}, 0);
  n.on_odometry(10'000, Pose2{});
  for (int64_t t = 100'000; t <= 500'000; t += 100'000) EXPECT_FALSE(n.on_tick(t));  // 10 Hz
  EXPECT_TRUE(n.on_tick(600'000));
  EXPECT_FALSE(n.on_tick(700'000));      // reported once
  n.on_odometry(710'000, std::nullopt);  // an unusable message still steps
  EXPECT_TRUE(n.on_path({}, 720'000));
}

TEST(ControllerNode, OneStampFarAheadDoesNotMakeTheOdometryStale) {
  FollowerOptions o;
  o.stale_timeout_s = 0.5;
  ControllerNode n(o);
  n.on_path({{1.0, 0, 0}}, 0);
  n.on_odometry(10'000, Pose2{});
  EXPECT_FALSE(n.on_tick(2'522'015'793'177'000'000));  // a corrupted MBOT_TIMESYNC
  n.on_odometry(20'000, Pose2{});
  EXPECT_FALSE(n.on_tick(30'000));
  EXPECT_EQ(n.now_us(), 30'000);
}

}  // namespace
}  // namespace mbot::control

namespace mbot::control {
namespace {

TEST(ControllerNode, CommandsWhileFollowingAndBrieflyAfterThenLeavesTheRobotToOthers) {
  FollowerOptions o;
  o.idle_command_s = 1.0;
  ControllerNode n(o);
  int64_t t = 1'000'000;
  Pose2 at;
  auto run_until = [&](int64_t end) {  // odometry at 100 Hz
    for (; t < end; t += 10'000) n.on_odometry(t, at);
  };
  n.on_odometry(t, at);
  EXPECT_TRUE(n.commanding());  // stops at the start
  run_until(2'100'000);
  EXPECT_FALSE(n.commanding());  // idle for more than 1 s: quiet
  n.on_path({{0.5, 0, 0}}, t);
  for (const int64_t start = t; t < 20'000'000 && !n.just_completed(); t += 10'000) {
    at.x = std::min(0.5, static_cast<double>(t - start) * 1e-7);
    n.on_odometry(t, at);
    EXPECT_TRUE(n.commanding()) << t;
  }
  ASSERT_TRUE(n.just_completed());
  run_until(t + 900'000);
  EXPECT_TRUE(n.commanding());  // stop commands just after the path
  run_until(t + 300'000);
  EXPECT_FALSE(n.commanding());
  n.on_path({}, t);  // an explicit stop: stop commands again
  run_until(t + 100'000);
  EXPECT_TRUE(n.commanding());
}

}  // namespace
}  // namespace mbot::control

namespace mbot::control {
namespace {

// A path through a wall 0.16 m ahead (the body's front 6 cm from it): the node's guard slows the
// robot and holds it 2 cm short, also once the wall is too near for the lidar to see; turning is
// still allowed, and a scan whose beams go past where the wall was (it moved) lets it drive.
TEST(ControllerNode, TheLidarGuardHoldsTheRobotShortOfAWallOnItsPath) {
  ControllerNode n{FollowerOptions{}};
  n.on_path({{1.0, 0, 0}}, 0);
  n.on_odometry(10'000, Pose2{});
  auto scan = [](int64_t utime, double wall_x) {  // the wall x = 0.16, beams 1 deg apart
    LaserScan s;
    s.utime = utime;
    for (int i = -20; i <= 20; ++i) {
      const double a = i * kPi / 180;
      s.ranges.push_back(static_cast<float>(wall_x / std::cos(a)));
      s.thetas.push_back(static_cast<float>(-a));
    }
    return s;
  };
  n.on_scan(scan(10'000, 0.16));
  const Command slowed = n.on_odometry(20'000, Pose2{});
  EXPECT_GT(slowed.v, 0.1);  // 4 cm of room beyond the margin: 0.2 m/s can still stop
  EXPECT_LT(slowed.v, 0.25);
  EXPECT_TRUE(n.guarded());
  const Pose2 near{0.041, 0, 0};
  n.on_odometry(30'000, near);
  n.on_scan(scan(30'000, 0.16 - 0.041));  // 0.12 m: below the lidar's 0.15 m, no echo
  EXPECT_EQ(n.on_odometry(40'000, near).v, 0.0);  // at the margin: held
  n.on_path({{0.041, 1.0, 0}}, 40'000);           // a path to the side: turning is not held
  EXPECT_GT(std::abs(n.on_odometry(50'000, near).w), 0.1);
  n.on_scan(scan(50'000, 2.0));
  n.on_path({{1.0, 0, 0}}, 60'000);
  EXPECT_GT(n.on_odometry(70'000, near).v, 0.05);  // points beside the beams' fan still slow it
}

}  // namespace
}  // namespace mbot::control
