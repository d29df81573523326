// The mission state machine on scripted inputs: a kinematic robot that integrates the direct
// commands and reaches the end of every path it is sent (or, scripted, stops short of it).
#include "mission/task_machine.hpp"
#include "mission/test_rooms.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mbot::mission {
namespace {

// A 4 m x 4 m room (5 cm cells, origin at its centre) with a wall block at (1, 1).
OccupancyGrid room() {
  return test::walled_room([](int x, int y) { return x >= 56 && x < 64 && y >= 56 && y < 64; });
}

struct Harness;
// One pallet and the forks: the pallet is seen from wherever it is ahead until it is lifted, a
// lift with the forks under it carries it at its pose in the robot's frame, a put-down leaves it
// there. The forks move to a named height or one in mm in 0.3 s. Their load is the carriage's
// weight (0.04 kg, as the simulated forks read it) and a carried pallet's (0.10 kg).
struct Forks {
  Pose2 pallet;
  bool carried = false;
  bool liftable = true;  ///< false: the lift leaves the pallet where it is (forks beside it)
  Pose2 in_robot;
  double height = 0, moving_until = 0;
  int64_t utime = 0;
  void step(Harness& h, const MachineOutput& out);
};

struct Harness {
  TaskMachine m;
  MachineInputs in;
  std::vector<Pose2> path;
  double dt = 0.01;
  bool follow = true;    ///< reach each path's end; false: stop 0.2 m short of it
  double short_m = 0;    ///< and this much short along the end's heading (the follower's tolerance)
  double odom_scale = 1;  ///< odometry's distance per true distance driven
  double spread = 0.01;   ///< what localization reports
  int paths = 0;
  bool camera = false;  ///< empty camera frames every 0.1 s (what the camera looked at)
  int steps = 0;
  std::optional<Forks> forks;  ///< a pallet and the forks, when the test has them
  Harness(const TaskSpec& t, const TaskMachineOptions& o, const Pose2& home,
          std::vector<sim::Zone> zones = {})
      : m(t, o, home, std::move(zones)) {
    m.set_map(room());
    in.odom = in.pose = home;
    in.have_pose = true;
  }
  void run(double seconds) {
    const double t_end = in.t_s + seconds;
    while (in.t_s < t_end && m.state() != MissionState::kDone &&
           m.state() != MissionState::kFailed) {
      in.spread_m = spread;
      const MachineOutput out = m.step(in);
      if (out.new_path) {
        path = out.path, ++paths;
        in.path_done = false;
      }
      const Pose2 before = in.pose;
      if (out.direct) {
        Pose2& p = in.pose;
        p.theta = wrap_angle(p.theta + out.w * dt);
        p.x += out.v * dt * std::cos(p.theta), p.y += out.v * dt * std::sin(p.theta);
      } else if (!in.path_done && !path.empty()) {
        Pose2 end = path.back();
        if (!follow) end.x -= 0.2;
        end.x -= short_m * std::cos(end.theta), end.y -= short_m * std::sin(end.theta);
        in.pose = end;
        in.path_done = true;
      }
      Pose2 step = relative(before, in.pose);
      step.x *= odom_scale, step.y *= odom_scale;
      in.odom = compose(in.odom, step);
      if (forks) forks->step(*this, out);
      if (camera && ++steps % 10 == 0) m.observe({}, in.odom, in.pose, steps);
      in.t_s += dt;
    }
  }
};

void Forks::step(Harness& h, const MachineOutput& out) {
  MachineInputs& in = h.in;
  std::optional<double> to = out.fork_mm;
  if (out.fork_command) to = *out.fork_command == "down" ? 0.0 : 60.0;
  if (to) height = *to, moving_until = in.t_s + 0.3;
  in.forks_moving = in.t_s < moving_until;
  in.fork_height_mm = in.forks_moving ? 0.0 : height;
  const Pose2 rel = relative(in.pose, pallet);
  if (liftable && !carried && in.fork_height_mm > 5 && rel.x < 0.25 && std::abs(rel.y) < 0.02)
    carried = true, in_robot = rel;
  if (carried && !in.forks_moving && height < 5) carried = false;
  if (carried) pallet = compose(in.pose, in_robot);
  in.fork_load_n = 0.39 + (carried ? 0.98 : 0.0);
  if (!carried && rel.x > 0.1 && rel.x < 2.0 && std::abs(rel.y) < rel.x) {
    forklift::FrameResult f;
    forklift::PalletObservation o;
    o.pallet_id = 1, o.in_robot = rel, o.range_m = std::hypot(rel.x, rel.y);
    f.pallets.push_back(o);
    h.m.observe(f, in.odom, in.pose, utime += 100000);
  }
}

TaskSpec navigate(std::vector<Pose2> wps) {
  TaskSpec t;
  t.kind = TaskKind::kNavigate;
  t.waypoints = std::move(wps);
  return t;
}

TEST(TaskMachine, NavigateVisitsEveryWaypointInOrderThenGoesHome) {
  Harness h(navigate({{1.0, 0, 0}, {-1.0, 1.0, 0}, {-1.0, -1.0, 0}}), {}, {0, 0, 0});
  h.run(60);
  EXPECT_EQ(h.m.state(), MissionState::kDone) << h.m.failure();
  EXPECT_EQ(h.m.waypoints_reached(), 3);
  EXPECT_EQ(h.paths, 4);  // three waypoints and home
  EXPECT_NEAR(h.in.pose.x, 0.0, 1e-9);
  EXPECT_NEAR(h.in.pose.y, 0.0, 1e-9);
}

TEST(TaskMachine, AWaypointInsideAWallFailsAfterABoundedNumberOfPlans) {
  TaskMachineOptions o;
  o.max_replans = 3;
  Harness h(navigate({{1.0, 0, 0}, {1.0, 1.0, 0}}), o, {0, 0, 0});  // (1, 1): the block
  h.run(60);
  ASSERT_EQ(h.m.state(), MissionState::kFailed);
  EXPECT_EQ(h.m.waypoints_reached(), 1);
  EXPECT_NE(h.m.failure().find("waypoint 2"), std::string::npos) << h.m.failure();
  EXPECT_LT(h.in.t_s, 10.0);  // three attempts a second apart, not the whole minute
}

TEST(TaskMachine, APathThatEndsShortIsPlannedAgainThenGivenUp) {
  TaskMachineOptions o;
  o.max_replans = 4;
  Harness h(navigate({{1.0, 0, 0}}), o, {0, 0, 0});
  h.follow = false;
  h.run(60);
  ASSERT_EQ(h.m.state(), MissionState::kFailed);
  EXPECT_EQ(h.paths, 4);
  EXPECT_NE(h.m.failure().find("short"), std::string::npos) << h.m.failure();
}

TEST(TaskMachine, AnUnknownStartTurnsInPlaceUntilLocalizedThenCarriesOn) {
  TaskSpec t = navigate({{1.0, 0, 0}});
  t.start_known = false;
  Harness h(t, {}, {0.5, 0.5, 0});
  h.spread = 1.0;
  h.run(3);
  EXPECT_EQ(h.m.state(), MissionState::kLocalize);
  EXPECT_GT(std::abs(h.in.pose.theta), 0.1);  // turning
  h.spread = 0.01;
  h.run(60);
  EXPECT_EQ(h.m.state(), MissionState::kDone) << h.m.failure();
  // home is where it localized (the start), not the constructor's guess
  EXPECT_NEAR(h.m.home().x, 0.5, 1e-9);
}

TEST(TaskMachine, LocalizationThatNeverConvergesFailsAtItsTimeout) {
  TaskSpec t = navigate({{1.0, 0, 0}});
  t.start_known = false;
  TaskMachineOptions o;
  o.localize_timeout_s = 20;
  Harness h(t, o, {0, 0, 0});
  h.spread = 1.0;
  h.run(60);
  ASSERT_EQ(h.m.state(), MissionState::kFailed);
  EXPECT_NEAR(h.in.t_s, 20.0, 0.1);
  EXPECT_NE(h.m.failure().find("localization"), std::string::npos);
}

TEST(TaskMachine, LostLocalizationIsRecoveredByTurningABoundedNumberOfTimes) {
  TaskMachineOptions o;
  o.max_relocalizations = 1;
  Harness h(navigate({{1.0, 0, 0}, {-1.0, 0, 0}}), o, {0, 0, 0});
  h.run(0.05);
  h.spread = 1.0;  // lost while navigating
  h.run(0.05);
  EXPECT_EQ(h.m.state(), MissionState::kLocalize);
  h.spread = 0.01;
  h.run(20);  // one turn, then on
  EXPECT_EQ(h.m.state(), MissionState::kDone) << h.m.failure();
  Harness h2(navigate({{1.0, 0, 0}}), o, {0, 0, 0});
  h2.spread = 1.0;  // lost and never found again: failed
  h2.run(200);
  EXPECT_EQ(h2.m.state(), MissionState::kFailed);
  // a kidnapped robot: the belief is still tight, but no pose near it fits the scan: lost too
  Harness h3(navigate({{1.0, 0, 0}}), {}, {0, 0, 0});
  h3.in.fit = 0.3;
  h3.run(0.01);
  EXPECT_EQ(h3.m.state(), MissionState::kLocalize);
  EXPECT_NE(h3.m.log().back().find("fit 0.30"), std::string::npos) << h3.m.log().back();
  h3.in.fit = 0.9;
  h3.run(20);
  EXPECT_EQ(h3.m.state(), MissionState::kDone) << h3.m.failure();
  Harness h4(navigate({{1.0, 0, 0}}), {}, {0, 0, 0});
  h4.in.fit = 0;  // no match tried (full SLAM's first scans): says nothing
  h4.run(20);
  EXPECT_EQ(h4.m.state(), MissionState::kDone) << h4.m.failure();
}

TEST(TaskMachine, TheRelocalizationBudgetIsPerGoal) {
  TaskMachineOptions o;
  o.max_relocalizations = 1;
  auto lose_once = [](Harness& h) {  // lost, then found again by turning
    h.spread = 1.0;
    h.run(0.01);
    EXPECT_EQ(h.m.state(), MissionState::kLocalize);
    h.spread = 0.01;
    for (int i = 0; i < 3000 && h.m.state() == MissionState::kLocalize; ++i) h.run(0.01);
  };
  // lost once on the way to each of three waypoints: each recovered
  Harness h(navigate({{1.0, 0, 0}, {-1.0, 0, 0}, {1.0, 0, 0}}), o, {0, 0, 0});
  for (int wp = 1; wp <= 3; ++wp) {
    h.run(0.01);
    ASSERT_EQ(h.m.waypoints_reached(), wp - 1);
    lose_once(h);
    for (int i = 0; i < 3000 && h.m.waypoints_reached() < wp; ++i) h.run(0.01);
    ASSERT_EQ(h.m.waypoints_reached(), wp) << h.m.failure();
  }
  h.run(30);
  EXPECT_EQ(h.m.state(), MissionState::kDone) << h.m.failure();
  // lost twice on the way to one: over the budget
  Harness h2(navigate({{1.0, 0, 0}}), o, {0, 0, 0});
  h2.run(0.01);
  lose_once(h2);
  ASSERT_EQ(h2.m.waypoints_reached(), 0);
  h2.spread = 1.0;
  h2.run(0.01);
  EXPECT_EQ(h2.m.state(), MissionState::kFailed);
  EXPECT_NE(h2.m.failure().find("more than 1 times"), std::string::npos) << h2.m.failure();
}

TaskSpec deliver() {
  TaskSpec t;
  t.kind = TaskKind::kDeliver;
  t.search = Region{-1.5, -1.5, 0.5, 0.5};
  t.zone = "drop";
  return t;
}

forklift::FrameResult seen(int id, const Pose2& in_robot) {
  forklift::FrameResult f;
  forklift::PalletObservation o;
  o.pallet_id = id;
  o.in_robot = in_robot;
  o.range_m = std::hypot(in_robot.x, in_robot.y);
  f.pallets.push_back(o);
  return f;
}

TEST(TaskMachine, SearchLooksAroundAtEachViewpointAndFailsWhenNothingIsThere) {
  Harness h(deliver(), {}, {0, 0, 0}, {{"drop", 1.5, -1.5, 0.5, 0.5}});
  h.run(600);
  ASSERT_EQ(h.m.state(), MissionState::kFailed);
  EXPECT_NE(h.m.failure().find("no pallet found"), std::string::npos) << h.m.failure();
  EXPECT_EQ(h.paths, 5);  // the region's centre and its four quarters
}

TEST(TaskMachine, ASeenPalletIsApproachedAtItsNearerOpeningFaceThenPicked) {
  Harness h(deliver(), {}, {0, 0, 0}, {{"drop", 1.5, -1.5, 0.5, 0.5}});
  // a pallet 1 m ahead, its -x face towards the robot: seen twice before the first step
  h.m.observe(seen(1, {1.0, 0, 0}), h.in.odom, h.in.pose, 0);
  h.m.observe(seen(1, {1.0, 0, 0}), h.in.odom, h.in.pose, 1);
  h.run(0.015);  // one step: the approach is planned
  ASSERT_EQ(h.m.state(), MissionState::kApproach);
  ASSERT_FALSE(h.path.empty());
  const Pose2& s = h.path.back();  // staging: on the +x normal, facing the pallet
  EXPECT_NEAR(s.y, 0.0, 0.06);
  EXPECT_LT(std::abs(angle_diff(s.theta, 0.0)), 0.05);
  EXPECT_LT(s.x, 1.0 - 0.075 - 0.5);
  h.run(0.5);
  EXPECT_EQ(h.m.state(), MissionState::kPick);
}

TEST(TaskMachine, APalletSeenTurnedOnTheWayIsApproachedAgainAtItsRealFace) {
  Harness h(deliver(), {}, {0, 0, 0}, {{"drop", 1.5, -1.5, 0.5, 0.5}});
  // first seen with its opening faces along x (the staging pose west of it)...
  h.m.observe(seen(1, {1.0, 0, 0}), h.in.odom, h.in.pose, 0);
  h.m.observe(seen(1, {1.0, 0, 0}), h.in.odom, h.in.pose, 1);
  h.run(0.015);  // one step: the approach is planned
  ASSERT_EQ(h.m.state(), MissionState::kApproach);
  ASSERT_LT(std::abs(angle_diff(h.path.back().theta, 0.0)), 0.05);
  const int paths = h.paths;
  // ...then, seen better, turned by 90 deg (faces along y): planned again for a face along y
  for (int k = 0; k < 6; ++k) h.m.observe(seen(1, {1.0, 0, kPi / 2}), h.in.odom, h.in.pose, 2 + k);
  h.run(0.015);
  EXPECT_GT(h.paths, paths);
  EXPECT_NEAR(std::abs(angle_diff(h.path.back().theta, 0.0)), kPi / 2, 0.2);
  bool said = false;
  for (const auto& l : h.m.log()) said = said || l.find("planned again") != std::string::npos;
  EXPECT_TRUE(said);
}

// The path follower stops within its tolerance (0.02 m short) and odometry over-reads distance
// by 3.6% (the calibrated simulator's wheels): the pallet still lands on the zone's centre, as
// the robot creeps the rest before putting it down and measures the insertion on the map pose.
TEST(TaskMachine, ADeliveredPalletLandsOnTheZoneDespiteAShortStopAndOdometryScale) {
  Harness h(deliver(), {}, {0, 0, 0}, {{"drop", 1.0, -1.0, 0.5, 0.5}});
  h.short_m = 0.02, h.odom_scale = 1.036;
  h.forks.emplace();
  h.forks->pallet = {1.0, 0, 0};
  h.run(300);
  ASSERT_EQ(h.m.state(), MissionState::kDone) << h.m.failure();
  ASSERT_FALSE(h.forks->carried);
  EXPECT_NEAR(h.forks->pallet.x, 1.0, 0.004);
  EXPECT_NEAR(h.forks->pallet.y, -1.0, 0.004);
  bool crept = false;
  for (const auto& l : h.m.log()) crept = crept || l.find("crept +0.020") != std::string::npos;
  EXPECT_TRUE(crept);
  // the pick's steps are logged (a fault during a pick is placed by them)
  std::string steps;
  for (const auto& l : h.m.log())
    if (const auto at = l.find(": pick: "); at != std::string::npos) steps += l.substr(at + 8) + " ";
  EXPECT_NE(steps.find("align insert lift"), std::string::npos) << steps;
}

TEST(TaskMachine, AFailedPickBacksOutAndTriesAgainABoundedNumberOfTimes) {
  TaskMachineOptions o;
  o.max_pick_attempts = 2;
  Harness h(deliver(), o, {0, 0, 0}, {{"drop", 1.5, -1.5, 0.5, 0.5}});
  h.run(0.5);
  h.m.observe(seen(1, {1.0, 0, 0}), h.in.odom, h.in.pose, 0);
  h.m.observe(seen(1, {1.0, 0, 0}), h.in.odom, h.in.pose, 1);
  // no more observations: the pick routine's detection times out, twice
  h.run(120);
  ASSERT_EQ(h.m.state(), MissionState::kFailed);
  EXPECT_NE(h.m.failure().find("pick failed 2 times"), std::string::npos) << h.m.failure();
  int backouts = 0;
  for (const auto& l : h.m.log()) backouts += l.find("back_out") != std::string::npos;
  EXPECT_EQ(backouts, 1);
}

// The empty forks read their carriage's weight (0.39 N, over the 0.3 N a pallet must add): a lift
// that leaves the pallet on the floor is a failed pick, not a pallet to carry.
TEST(TaskMachine, ALiftThatLeavesThePalletBehindIsRetriedNotCarried) {
  TaskMachineOptions o;
  o.max_pick_attempts = 2;
  Harness h(deliver(), o, {0, 0, 0}, {{"drop", 1.0, -1.0, 0.5, 0.5}});
  h.forks.emplace();
  h.forks->pallet = {1.0, 0, 0};
  h.forks->liftable = false;
  bool carried = false;
  for (int k = 0; k < 30000 && h.m.state() != MissionState::kFailed; ++k) {
    h.run(0.01);
    carried = carried || h.m.state() == MissionState::kCarry;
  }
  EXPECT_FALSE(carried);
  ASSERT_EQ(h.m.state(), MissionState::kFailed);
  EXPECT_NE(h.m.failure().find("pick failed 2 times"), std::string::npos) << h.m.failure();
  EXPECT_NE(h.m.failure().find("lifted 0.00 N (0.39 N on the forks, 0.39 N empty)"),
            std::string::npos)
      << h.m.failure();
}

TaskSpec warehouse() {
  TaskSpec t;
  t.kind = TaskKind::kWarehouse;
  t.stack = 2;
  t.pallet_count = 3;
  t.spots = {{1.2, -1.4, 0}, {1.2, -1.2, kPi / 2}};
  return t;
}

TEST(TaskMachine, AWarehouseExploresThenFetchesTheNearestPalletSeen) {
  Harness h(warehouse(), {}, {0, 0, 0}, {{"drop", 1.2, -1.3, 0.6, 0.6}});
  h.run(0.05);
  ASSERT_EQ(h.m.state(), MissionState::kExplore);
  EXPECT_EQ(h.paths, 0);  // the exploration drives, not the machine
  for (int k = 0; k < 2; ++k) {
    h.m.observe(seen(1, {-1.5, 0.5, 0}), h.in.odom, h.in.pose, k);  // 1.58 m away
    h.m.observe(seen(2, {0.0, 0.9, 0}), h.in.odom, h.in.pose, k);   // 0.9 m away
  }
  h.run(1);
  EXPECT_EQ(h.m.state(), MissionState::kExplore);
  h.m.exploration_done(true, "no frontier left");
  h.run(0.015);
  ASSERT_EQ(h.m.state(), MissionState::kApproach) << h.m.failure();
  ASSERT_FALSE(h.path.empty());
  // staging before pallet 2 (at (0, 0.9)): on its x normal
  EXPECT_NEAR(h.path.back().y, 0.9, 0.06);
}

// Task 4 with a pallet the exploration did not see: after the first delivery the search goes
// where the camera has not looked (nearest first) until it has looked everywhere it can, then
// to every viewpoint of the grid once more (a frame may have missed a pallet), then home.
TEST(TaskMachine, TheWholeMapSearchGoesWhereTheCameraHasNotLookedThenEverywhere) {
  TaskSpec t = warehouse();
  t.stack = 1, t.pallet_count = 2;
  Harness h(t, {}, {0, 0, 0}, {{"drop", 1.2, -1.3, 0.6, 0.6}});
  h.camera = true;
  h.forks.emplace();
  h.forks->pallet = {1.0, 0, 0};
  h.run(0.05);
  ASSERT_EQ(h.m.state(), MissionState::kExplore);
  const double explored = h.m.looked_fraction();
  EXPECT_LT(explored, 0.3);  // one frame's sector
  h.m.exploration_done(true, "no frontier left");
  h.run(900);
  ASSERT_EQ(h.m.state(), MissionState::kDone) << h.m.failure();
  EXPECT_EQ(h.m.delivered(), 1);
  int guided = 0, everywhere = -1, grid = 0;
  for (const auto& l : h.m.log()) {
    if (l.find("places a pallet could hide in view") != std::string::npos) ++guided;
    if (l.find("looked everywhere it can") != std::string::npos) everywhere = guided;
    if (l.find("searched everywhere: 1 of 2") != std::string::npos) grid = 1;
  }
  EXPECT_GE(guided, 1);
  EXPECT_EQ(everywhere, guided);  // the grid pass came after the guided one
  EXPECT_EQ(grid, 1);
  EXPECT_GT(h.m.looked_fraction(), 0.95);
}

// The search turns in place (at its start and at each viewpoint): the fork tips, 0.21 m ahead
// of the axle, sweep a circle. Seed 8 of task 4's room pushed its stack that way (0.055 m, past
// the zone's 0.15 m) looking around at a viewpoint beside it.
TEST(TaskMachine, TheForksSweepIsKeptClearOfThePalletsItKnows) {
  Harness h(warehouse(), {}, {0, 0, 0}, {{"drop", 1.2, -1.3, 0.6, 0.6}});
  h.m.observe(seen(1, {0.40, 0, 0}), h.in.odom, h.in.pose, 0);   // its face 0.325 m ahead
  h.m.observe(seen(2, {0.0, -0.30, 0}), h.in.odom, h.in.pose, 0);  // its side 0.225 m away
  EXPECT_EQ(h.m.pallet_in_sweep({0, 0, 0}), 2);
  EXPECT_EQ(h.m.pallet_in_sweep({0, 0.10, kPi / 2}), std::nullopt);  // 0.325 / 0.325 m: clear
  EXPECT_EQ(h.m.pallet_in_sweep({0.18, 0.0, kPi}), 1);  // 0.145 m from pallet 1's face
}

TEST(TaskMachine, TheExplorationKeepsTheForksReachFromKnownPalletsButNotInPassages) {
  TaskMachineOptions o;
  Harness h(warehouse(), o, {0, 0, 0}, {{"drop", 1.2, -1.3, 0.6, 0.6}});
  h.m.observe(seen(1, {1.0, -1.0, 0}), h.in.odom, h.in.pose, 0);  // in the open
  h.m.observe(seen(2, {-1.5, 0.0, 0}), h.in.odom, h.in.pose, 0);  // 0.325 m from a wall
  h.m.observe(seen(3, {0.3, 0.0, 0}), h.in.odom, h.in.pose, 0);   // 0.225 m from home
  const OccupancyGrid painted = h.m.painted_map(false);
  const auto occupied = [](const OccupancyGrid& g, double x, double y) {
    return g.at(g.cell_x(x), g.cell_y(y)) > 0;
  };
  // 0.05-0.1 m beside pallet 1 (the planner keeps the robot's centre 0.11 m more away): the
  // body would clear it there, the fork tips turning would not
  const OccupancyGrid away = h.m.explore_map({-0.5, -1.0, 0});
  EXPECT_FALSE(occupied(painted, 1.0, -0.86));
  EXPECT_FALSE(occupied(painted, 1.18, -1.0));
  EXPECT_TRUE(occupied(away, 1.0, -0.86));
  EXPECT_TRUE(occupied(away, 1.18, -1.0));
  EXPECT_EQ(h.m.pallet_in_sweep({1.0, -0.72, 0}), 1);
  EXPECT_EQ(h.m.pallet_in_sweep({1.0, -0.60, 0}), std::nullopt);
  // between pallet 2 and the wall the robot still fits (planner radius from both)
  planning::DistanceGridOptions d = o.planner.grid();
  const planning::CostGrid c = planning::make_cost_grid(away, d);
  const auto open = [&](double x, double y) {
    const int cx = away.cell_x(x), cy = away.cell_y(y);
    return !c.blocked[static_cast<size_t>(cy) * c.width + cx];
  };
  int passable = 0;
  for (double x = -1.88; x < -1.58; x += 0.05) passable += open(x, 0.0);
  EXPECT_GE(passable, 1);
  EXPECT_TRUE(occupied(away, -1.5, 0.16));  // its open side is grown
  // pallet 3 is within the reach of home: never grown, so home stays reachable
  EXPECT_FALSE(occupied(away, 0.3, 0.16));
  // standing within pallet 1's reach, the robot is not boxed in
  const OccupancyGrid near = h.m.explore_map({1.0, -0.78, 0});
  EXPECT_FALSE(occupied(near, 1.0, -0.86));
  EXPECT_TRUE(occupied(near, -1.5, 0.16));
}

TEST(TaskMachine, AWarehouseFailsWhenTheExplorationFailsOrFindsNoPallet) {
  Harness h(warehouse(), {}, {0, 0, 0}, {{"drop", 1.2, -1.3, 0.6, 0.6}});
  h.run(0.05);
  h.m.exploration_done(false, "stuck");
  h.run(0.05);
  ASSERT_EQ(h.m.state(), MissionState::kFailed);
  EXPECT_NE(h.m.failure().find("exploration failed: stuck"), std::string::npos);
  Harness h2(warehouse(), {}, {0, 0, 0}, {{"drop", 1.2, -1.3, 0.6, 0.6}});
  h2.run(0.05);
  h2.m.exploration_done(true, "");
  h2.run(0.05);
  ASSERT_EQ(h2.m.state(), MissionState::kFailed);
  EXPECT_NE(h2.m.failure().find("no pallet seen"), std::string::npos);
}

TEST(TaskMachine, StopShortPutsACarriedPalletOnTheGoal) {
  // the path ends where the goal is d ahead, facing it
  const std::vector<Pose2> path = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}};
  const double d = 0.2;
  const auto p = stop_short(path, {2, 2, 0}, d);
  ASSERT_EQ(p.size(), 3u);
  const Pose2& e = p.back();
  EXPECT_NEAR(e.x, 2.0, 1e-9);
  EXPECT_NEAR(e.y, 1.8, 1e-9);
  EXPECT_NEAR(e.x + d * std::cos(e.theta), 2.0, 1e-9);
  EXPECT_NEAR(e.y + d * std::sin(e.theta), 2.0, 1e-9);
  // already within d: turn in place to face it
  const auto q = stop_short({{2, 1.9, 0}, {2, 2, 0}}, {2, 2, 0}, d);
  EXPECT_NEAR(q.back().x, 2.0, 1e-9);
  EXPECT_NEAR(q.back().theta, kPi / 2, 1e-9);
}

}  // namespace
}  // namespace mbot::mission
