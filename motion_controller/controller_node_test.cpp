// The controller process's logic (controller_node.hpp): when a path starts, stopping on stale
// odometry once, an empty path stops at once.
#include "motion_controller/controller_node.hpp"

#include <gtest/gtest.h>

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
