// The mission process's logic on scripted messages: it waits for SLAM to run in the task's mode,
// follows the machine's paths on the corrected pose, applies a camera frame at the first
// ODOMETRY after the tick it was taken in (whichever message came first), and says when
// MISSION_STATUS is due.
#include "mission/mission_node.hpp"
#include "mission/test_rooms.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mbot::mission {
namespace {

OccupancyGrid room() { return test::walled_room(); }  // 4 m x 4 m, walls on the border

TaskSpec navigate() {
  TaskSpec t;
  t.kind = TaskKind::kNavigate;
  t.waypoints = {{1.0, 0.0, 0.0}};
  return t;
}

TaskSpec deliver() {
  TaskSpec t;
  t.kind = TaskKind::kDeliver;
  t.search = Region{-1.5, -1.5, 0.5, 0.5};
  return t;
}

constexpr int64_t kTick = 10'000;

TEST(MissionNode, DrivesOnlyOnceSlamLocalizesInTheGivenMap) {
  MissionNode n(navigate(), {}, {0, 0, 0}, {}, room());
  // SLAM still in its profile's full mode: its poses are in another frame
  n.on_slam_health({0, false, 5, 0.01, 0.9});
  n.on_slam_pose({0, {0.5, 0.5, 0}});
  MissionCommands c = n.on_odometry(kTick, {0, 0, 0});
  EXPECT_EQ(c.motor.v, 0.0);
  EXPECT_EQ(c.motor.w, 0.0);
  // localization's first scan: its pose, then its status (the order slam publishes them); the
  // odometry (0, 0) is in its own frame: nothing is planned from it
  n.on_slam_pose({2 * kTick, {-0.5, 0.3, 0}});
  c = n.on_odometry(2 * kTick + 5000, {0, 0, 0});
  EXPECT_FALSE(c.new_plan) << "planned before SLAM's status: from the odometry's frame";
  n.on_slam_health({2 * kTick, true, 1, 0.01, 0.9});
  bool moved = false, planned = false;
  for (int k = 3; k < 300; ++k) {
    c = n.on_odometry(k * kTick, {0, 0, 0});
    moved = moved || c.motor.v != 0.0 || c.motor.w != 0.0;
    planned = planned || c.new_plan;
  }
  EXPECT_TRUE(planned);
  EXPECT_TRUE(moved);
  EXPECT_EQ(n.machine().state(), MissionState::kNavigate);
  ASSERT_FALSE(n.plans().empty());
  EXPECT_NEAR(n.plans().front().front().x, -0.5, 0.05) << "planned from SLAM's pose";
  EXPECT_NEAR(n.plans().front().front().y, 0.3, 0.05);
  EXPECT_NEAR(n.plans().front().back().x, 1.0, 0.05);
}

TEST(MissionNode, TheSameOdometryAgainIsNotASecondStep) {
  // the simulator resends a tick while a participant is slow to acknowledge it: the run must be
  // the one without the resend, and the repeat gets the first's motor command
  MissionNode once(navigate(), {}, {0, 0, 0}, {}, room()), twice(navigate(), {}, {0, 0, 0}, {},
                                                                 room());
  for (auto* n : {&once, &twice}) {
    n->on_slam_pose({kTick, {0, 0, 0}});
    n->on_slam_health({kTick, true, 1, 0.01, 0.9});
  }
  Pose2 at;
  int statuses_once = 0, statuses_twice = 0;
  for (int k = 2; k < 400; ++k) {
    const MissionCommands a = once.on_odometry(k * kTick, at);
    const MissionCommands b = twice.on_odometry(k * kTick, at);
    const MissionCommands again = twice.on_odometry(k * kTick, at);
    ASSERT_EQ(a.motor.v, b.motor.v) << k;
    ASSERT_EQ(a.motor.w, b.motor.w) << k;
    ASSERT_EQ(again.motor.v, b.motor.v) << k;
    ASSERT_EQ(again.motor.w, b.motor.w) << k;
    EXPECT_FALSE(again.status || again.new_plan || again.forks) << k;
    statuses_once += a.status, statuses_twice += b.status;
    at.theta += a.motor.w * 0.01;  // the robot moves as commanded; SLAM agrees
    at.x += a.motor.v * 0.01 * std::cos(at.theta), at.y += a.motor.v * 0.01 * std::sin(at.theta);
    for (auto* n : {&once, &twice}) n->on_slam_pose({k * kTick, at});
  }
  EXPECT_GT(at.x, 0.05);  // it drove: a real test
  EXPECT_EQ(statuses_once, statuses_twice);
  EXPECT_EQ(once.machine().log(), twice.machine().log());
}

TEST(MissionNode, WaitsForItsStartAndStandsStillWhilePaused) {
  MissionNodeOptions o;
  o.wait_for_start = true;
  MissionNode n(navigate(), {}, {0, 0, 0}, o, room());
  n.on_slam_health({0, true, 1, 0.01, 0.9});
  n.on_slam_pose({0, {-0.5, 0.3, 0}});
  bool moved = false, planned = false, status = false;
  for (int k = 1; k < 200; ++k) {
    const auto c = n.on_odometry(k * kTick, {0, 0, 0});
    moved = moved || c.motor.v != 0.0 || c.motor.w != 0.0;
    planned = planned || c.new_plan;
    status = status || c.status;
  }
  EXPECT_TRUE(n.paused());
  EXPECT_FALSE(moved);
  EXPECT_FALSE(planned);
  EXPECT_TRUE(status) << "MISSION_STATUS still goes out while paused";
  n.set_paused(false);  // "resume": the task begins
  EXPECT_TRUE(n.on_odometry(200 * kTick, {0, 0, 0}).status) << "at once, saying it runs";
  for (int k = 201; k < 400 && !moved; ++k) {
    const auto c = n.on_odometry(k * kTick, {0, 0, 0});
    moved = c.motor.v != 0.0 || c.motor.w != 0.0;
  }
  EXPECT_TRUE(moved);
  n.set_paused(true);
  const auto c = n.on_odometry(401 * kTick, {0, 0, 0});
  EXPECT_EQ(c.motor.v, 0.0);
  EXPECT_EQ(c.motor.w, 0.0);
}

TEST(MissionNode, AFrameIsAppliedAtTheFirstOdometryAfterItsTick) {
  MissionNode n(deliver(), {{"drop", 1.5, -1.5, 0.5, 0.5}}, {0, 0, 0}, {}, room());
  n.on_slam_health({0, true, 1, 0.01, 0.9});
  n.on_slam_pose({0, {0, 0, 0}});
  n.on_odometry(kTick, {0, 0, 0});
  forklift::FrameResult f;
  forklift::PalletObservation o;
  o.pallet_id = 1, o.in_robot = {1.0, 0.0, 0.0}, o.range_m = 1.0;
  f.pallets.push_back(o);
  // taken during tick 2 (stamped between ticks 1 and 2), arriving before ODOMETRY 2
  n.on_frame(f, 2 * kTick - 3000);
  n.on_odometry(2 * kTick, {0, 0, 0});
  EXPECT_TRUE(n.machine().pallets().empty()) << "applied in the tick it was taken in";
  n.on_odometry(3 * kTick, {0, 0, 0});
  ASSERT_EQ(n.machine().pallets().size(), 1u);
  EXPECT_NEAR(n.machine().pallets()[0].pose.x, 1.0, 1e-6);
}

TEST(MissionNode, StatusIsDueOnChangesAndAtItsPeriod) {
  MissionNodeOptions o;
  o.status_period_s = 0.5;
  MissionNode n(navigate(), {}, {0, 0, 0}, o, room());
  EXPECT_TRUE(n.on_odometry(kTick, {0, 0, 0}).status);  // the first
  int due = 0;
  for (int k = 2; k <= 100; ++k) due += n.on_odometry(k * kTick, {0, 0, 0}).status ? 1 : 0;
  EXPECT_EQ(due, 1);  // nothing changes without SLAM: once in the second that passed
}

TEST(MissionNode, ARestartedBoardsOdometryIsContinuedFromTheLastPose) {
  // the firmware killed mid-pick: its odometry stops, and the restarted one starts again at
  // zero. The mission (its own controller; the pick runs on odometry) continues it from the last
  // pose, so the pose carried from SLAM's last one does not jump back by what was driven.
  MissionNode n(navigate(), {}, {0, 0, 0}, {}, room());
  n.on_slam_health({0, true, 1, 0.01, 0.9});
  n.on_odometry(0, {0, 0, 0});
  n.on_slam_pose({0, {-0.5, 0.3, 0}});
  for (int k = 1; k <= 50; ++k) n.on_odometry(k * kTick, {0.01 * k, 0, 0});  // 0.5 m
  ASSERT_TRUE(n.map_pose());
  const double before = n.map_pose()->x;
  EXPECT_NEAR(before, 0.0, 0.02);
  EXPECT_EQ(n.odometry_restarts(), 0);
  const int64_t back = 50 * kTick + 3'000'000;  // 3 s without odometry, then from zero
  for (int k = 0; k <= 5; ++k) n.on_odometry(back + k * kTick, {0.01 * k, 0, 0});
  EXPECT_EQ(n.odometry_restarts(), 1);
  ASSERT_TRUE(n.map_pose());
  EXPECT_NEAR(n.map_pose()->x, before + 0.05, 0.02) << "jumped back with the board's zero";
}

}  // namespace
}  // namespace mbot::mission
