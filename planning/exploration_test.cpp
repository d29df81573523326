// Frontier detection on hand-made grids and the exploration state machine's transitions on a fake
// map sequence.
#include "planning/exploration.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace mbot::planning {
namespace {

// A room: walls at the border, free inside; optionally an unknown region on the right.
OccupancyGrid room(int w, int h, int unknown_from_x = 1 << 30) {
  OccupancyGrid g(w, h, 0.05, 0, 0, -100);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (x == 0 || y == 0 || x == w - 1 || y == h - 1)
        g.at(x, y) = 100;
      else if (x >= unknown_from_x)
        g.at(x, y) = 0;
    }
  return g;
}

/// A small robot (5 cm radius) on the tests' 5 cm grids, looking around for init_time_s first.
ExplorationOptions small_robot(double init_time_s) {
  ExplorationOptions o;
  o.robot_radius = 0.05;
  o.init_time_s = init_time_s;
  return o;
}

TEST(Frontiers, UnknownCellsTouchingFreeSpaceFormOneComponent) {
  const auto g = room(40, 20, 30);
  FrontierOptions o;
  o.min_cells = 3;
  const auto f = find_frontiers(g, o);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].cells.size(), 18u);  // column x = 30, rows 1..18
  EXPECT_NEAR(f[0].cx, 30.5 * 0.05, 1e-9);
}

TEST(Frontiers, SmallComponentsAreIgnoredAndClosedRoomsHaveNone) {
  auto g = room(20, 20);
  EXPECT_TRUE(find_frontiers(g, FrontierOptions{}).empty());
  g.at(10, 10) = 0;  // one unknown cell: a component of 1 < min_cells
  EXPECT_TRUE(find_frontiers(g, FrontierOptions{}).empty());
}

TEST(Frontiers, OnlyReachableFrontiersCount) {
  auto g = room(40, 20, 30);
  for (int y = 1; y < 19; ++y) g.at(20, y) = 100;  // a wall cuts the robot off from the frontier
  DistanceGridOptions d;
  d.robot_radius = 0.05;
  const auto c = make_cost_grid(g, d);
  const auto all = find_frontiers(g, FrontierOptions{});
  ASSERT_EQ(all.size(), 1u);
  EXPECT_TRUE(reachable_frontiers(g, c, 5, 10, all).empty());
  g.at(20, 10) = g.at(20, 9) = g.at(20, 11) = g.at(20, 8) = g.at(20, 12) = -100;  // open a door
  const auto c2 = make_cost_grid(g, d);
  EXPECT_EQ(reachable_frontiers(g, c2, 5, 10, all).size(), 1u);
}

TEST(Frontiers, AGoalAcrossAThinWallDoesNotCount) {
  // free upper part with the robot; a 1-cell wall at y = 10; below it a known-free strip closed
  // off from the robot, then unknown space: the strip's frontier is 3 cells from the robot's side
  OccupancyGrid g(30, 30, 0.05, 0, 0, -100);
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 30; ++x) {
      if (x == 0 || y == 0 || x == 29 || y == 29 || y == 10)
        g.at(x, y) = 100;
      else if (y < 8)
        g.at(x, y) = 0;  // unknown below the strip (rows 8-9)
    }
  DistanceGridOptions d;
  d.robot_radius = 0.025;  // half a cell: the strip and the cells beside the wall are open to it
  d.unknown_is_obstacle = true;
  const auto c = make_cost_grid(g, d);
  const auto all = find_frontiers(g, FrontierOptions{});
  ASSERT_EQ(all.size(), 1u);
  // the robot's side is within search_m (0.25 m = 5 cells) of the frontier, but behind the wall
  EXPECT_TRUE(reachable_frontiers(g, c, 15, 20, all, 0.25).empty());
  // a weakly occupied wall (a few stray hits) hides it unless wall_logodds lets it through
  for (int x = 1; x < 29; ++x) g.at(x, 10) = 20;
  EXPECT_TRUE(reachable_frontiers(g, c, 15, 20, all, 0.25).empty());
  EXPECT_EQ(reachable_frontiers(g, c, 15, 20, all, 0.25, 64).size(), 1u);
  for (int x = 1; x < 29; ++x) g.at(x, 10) = 100;
  // with a door in the wall the goal is on the frontier's side
  for (int x = 3; x <= 7; ++x) g.at(x, 10) = -100;
  const auto c2 = make_cost_grid(g, d);
  const auto r = reachable_frontiers(g, c2, 15, 20, all, 0.25);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_LT(r[0].goal.second, 10);
}

TEST(Frontiers, RayGapsBetweenBeamsAreFilled) {
  auto g = room(20, 20);
  g.at(10, 10) = 0;  // speckle with free cells left and right
  EXPECT_LT(fill_ray_gaps(g).at(10, 10), 0);
}

TEST(Exploration, StateMachineRunsToCompletionOnAFakeMapSequence) {
  ExplorationOptions o = small_robot(1.0);
  Exploration ex(o);
  const Pose2 home{0.5, 0.5, 0};
  auto partly_known = room(40, 20, 30);
  EXPECT_EQ(ex.update(partly_known, home, 0.0).state, ExploreState::kInitializing);
  auto out = ex.update(partly_known, home, 1.5);
  EXPECT_EQ(out.state, ExploreState::kExploring);
  ASSERT_TRUE(out.new_path);
  EXPECT_GT(out.path.back().x, 1.2);  // toward the frontier at x ~ 1.5 m
  // the robot drove there and the map is now complete: no frontier left -> home
  const auto known = room(40, 20);
  out = ex.update(known, out.path.back(), 5.0);
  EXPECT_EQ(out.state, ExploreState::kReturningHome) << state_name(out.state) << " " << out.message;
  ASSERT_TRUE(out.new_path) << out.message;
  EXPECT_NEAR(out.path.back().x, home.x, 1e-9);
  EXPECT_NEAR(out.path.back().y, home.y, 1e-9);
  out = ex.update(known, Pose2{0.51, 0.5, 0}, 20.0);
  EXPECT_EQ(out.state, ExploreState::kCompleted);
}

TEST(Exploration, FailsWhenHomeCannotBeReached) {
  ExplorationOptions o = small_robot(0.5);
  Exploration ex(o);
  auto g = room(40, 20);
  EXPECT_EQ(ex.update(g, Pose2{0.5, 0.5, 0}, 0.0).state, ExploreState::kInitializing);
  for (int y = 1; y < 19; ++y) g.at(20, y) = 100;  // a wall appears between the robot and home
  const auto out = ex.update(g, Pose2{1.5, 0.5, 0}, 1.0);
  EXPECT_EQ(out.state, ExploreState::kFailed);
  EXPECT_NE(out.message.find("cannot plan home"), std::string::npos) << out.message;
}

TEST(Exploration, EmptyMapsWaitAndMapsMayChangeSize) {
  ExplorationOptions o = small_robot(0.5);
  Exploration ex(o);
  const Pose2 home{0.5, 0.5, 0};
  auto out = ex.update(OccupancyGrid{}, home, 0.0);
  EXPECT_EQ(out.state, ExploreState::kInitializing);
  EXPECT_NE(out.message.find("empty"), std::string::npos);
  OccupancyGrid broken = room(10, 10);
  broken.cells.resize(3);  // width * height disagrees with the cells
  EXPECT_EQ(ex.update(broken, home, 0.2).state, ExploreState::kInitializing);
  // a small map, then a larger one with another origin (SLAM maps grow): still exploring
  EXPECT_EQ(ex.update(room(40, 20, 30), home, 1.0).state, ExploreState::kInitializing);
  out = ex.update(room(40, 20, 30), home, 1.6);  // the clock starts with the first usable map
  EXPECT_EQ(out.state, ExploreState::kExploring);
  OccupancyGrid bigger = room(80, 40, 60);
  bigger.origin_x = bigger.origin_y = -0.5;
  out = ex.update(bigger, out.path.back(), 4.0);  // at the old frontier; replanning is due
  EXPECT_EQ(out.state, ExploreState::kExploring) << out.message;
  EXPECT_GT(out.frontiers, 0);
  ASSERT_TRUE(out.new_path) << out.message;
  EXPECT_GT(out.path.back().x, 2.2);  // toward the new frontier at x ~ 2.5 m
}

TEST(Exploration, AFrontierTheRobotStandsAtIsBlacklisted) {
  ExplorationOptions o = small_robot(0.5);
  Exploration ex(o);
  const auto g = room(40, 20, 30);  // frontier at x ~ 1.5 m
  ex.update(g, Pose2{0.5, 0.5, 0}, 0.0);
  auto out = ex.update(g, Pose2{0.5, 0.5, 0}, 1.0);
  ASSERT_TRUE(out.new_path);
  const Pose2 there = out.path.back();
  // the robot arrived but the map did not change (the sensor cannot clear that frontier)
  for (double t = 3.0; t < 12.0 && out.state == ExploreState::kExploring; t += 2.5)
    out = ex.update(g, there, t);
  EXPECT_FALSE(ex.blacklist().empty());
  EXPECT_EQ(out.state, ExploreState::kReturningHome) << out.message;
}

TEST(Exploration, AFrontierGivenUpForNoProgressGetsOneMoreTry) {
  ExplorationOptions o = small_robot(0.5);
  o.progress_timeout_s = 5.0;
  const auto g = room(40, 20, 30);  // frontier at x ~ 1.5 m
  const Pose2 stuck{0.5, 0.5, 0};   // the robot never gets closer
  struct Result {
    int retries = 0, paths_to_frontier = 0;
    double t_home = -1;
    size_t blacklisted = 0;
  };
  auto run = [&](bool retry) {
    o.retry_no_progress = retry;
    Exploration ex(o);
    Result r;
    for (double t = 0.0; t < 60.0 && r.t_home < 0; t += 0.5) {
      const auto out = ex.update(g, stuck, t);
      r.retries += out.message.find("retrying 1 given up for no progress") != std::string::npos;
      r.paths_to_frontier += out.new_path && out.state == ExploreState::kExploring;
      if (out.state == ExploreState::kReturningHome || out.state == ExploreState::kCompleted)
        r.t_home = t;
    }
    r.blacklisted = ex.blacklist().size();
    return r;
  };
  const auto with = run(true), without = run(false);
  // without a retry: given up after one timeout, then home
  EXPECT_EQ(without.retries, 0);
  EXPECT_EQ(without.paths_to_frontier, 1);
  EXPECT_GT(without.t_home, 5.0);
  EXPECT_LT(without.t_home, 10.0);
  EXPECT_EQ(without.blacklisted, 1u);
  // with it: one retry, a second path to the same frontier, a second timeout, then home for good
  EXPECT_EQ(with.retries, 1);
  EXPECT_EQ(with.paths_to_frontier, 2);
  EXPECT_GT(with.t_home, 10.0);
  EXPECT_LT(with.t_home, 15.0);
  EXPECT_EQ(with.blacklisted, 1u);
}

TEST(Exploration, ProgressIsMeasuredAlongAWindingPath) {
  // 5.5 m x 2 m; a wall at y = 1 m from the west wall to x = 5 m; the unknown corner lies below
  // it in the west, the robot above it in the west: its path runs east, round the wall's end and
  // back west, so the straight-line distance to the goal grows for most of the way (about 37 s
  // at 0.2 m/s before it drops below the starting distance, more than the 20 s timeout)
  OccupancyGrid g(110, 40, 0.05, 0, 0, -100);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 110; ++x) {
      if (x == 0 || y == 0 || x == 109 || y == 39 || (y == 20 && x < 100))
        g.at(x, y) = 100;
      else if (x < 12 && y < 12)
        g.at(x, y) = 0;
    }
  ExplorationOptions o = small_robot(0.5);
  o.progress_timeout_s = 20.0;
  Exploration ex(o);
  Pose2 robot{0.5, 1.5, 0};
  std::vector<Pose2> path;
  size_t next = 1;
  const double v = 0.2, dt = 0.5;
  bool gave_up = false;
  double start_dist = -1, max_dist = 0, tx = 0, ty = 0;
  ExploreState state = ExploreState::kInitializing;
  for (double t = 0.0; t < 120.0 && !gave_up && state != ExploreState::kReturningHome; t += dt) {
    const auto out = ex.update(g, robot, t);
    state = out.state;
    gave_up = out.message.find("no progress") != std::string::npos;
    if (state == ExploreState::kReturningHome) break;
    if (out.new_path) path = out.path, next = 1;
    if (out.have_target && out.state == ExploreState::kExploring) {
      tx = out.target_x, ty = out.target_y;
      const double d = std::hypot(robot.x - tx, robot.y - ty);
      if (start_dist < 0) start_dist = d;
      max_dist = std::max(max_dist, d);
    }
    // follow the path at v
    double step = v * dt;
    while (step > 0 && next < path.size()) {
      const double d = distance(robot, path[next]);
      if (d <= step) {
        robot = {path[next].x, path[next].y, 0};
        step -= d;
        ++next;
      } else {
        robot.x += step / d * (path[next].x - robot.x);
        robot.y += step / d * (path[next].y - robot.y);
        step = 0;
      }
    }
  }
  EXPECT_GT(max_dist, start_dist + 3.0);  // the path did lead away from the goal
  EXPECT_FALSE(gave_up);
  // it drove all the way: the goal reached, then given up only because the map never changes
  EXPECT_EQ(state, ExploreState::kReturningHome);
  EXPECT_LT(std::hypot(robot.x - tx, robot.y - ty), o.reach_tolerance);
}

}  // namespace
}  // namespace mbot::planning

namespace mbot::planning {
namespace {

TEST(Exploration, AStalledRobotGetsItsPathOnceMorePerStall) {
  ExplorationOptions o = small_robot(0.5);
  o.progress_timeout_s = 20.0;
  o.resend_after_s = 5.0;
  o.replan_period_s = 2.0;
  Exploration ex(o);
  const auto g = room(40, 20, 30);
  const Pose2 stuck{0.5, 0.5, 0};  // a controller that lost its path: the robot stands
  std::vector<double> paths;
  for (double t = 0.0; t < 19.0; t += 0.5)
    if (ex.update(g, stuck, t).new_path) paths.push_back(t);
  ASSERT_EQ(paths.size(), 2u);  // the first, and once more after 5 s without progress
  EXPECT_GT(paths[1] - paths[0], 5.0);
  EXPECT_LT(paths[1] - paths[0], 6.1);
}

TEST(Exploration, ARestartedProcessContinuesTheRunFromItsCheckpoint) {
  ExplorationOptions o = small_robot(1.0);
  const auto g = room(40, 20, 30);
  Exploration first(o);
  first.update(g, Pose2{0.5, 0.5, 0}, 3.0);
  ASSERT_TRUE(first.start_time());
  const std::string path = ::testing::TempDir() + "exploration_checkpoint_test";
  write_exploration_checkpoint(path, *first.start_time(), first.home());
  std::string why;
  const auto saved = read_exploration_checkpoint(path, why);
  ASSERT_TRUE(saved) << why;
  EXPECT_DOUBLE_EQ(saved->first, 3.0);
  Exploration again(o);  // restarted at t = 40 s, 1 m from home
  again.resume(saved->first, saved->second);
  const auto out = again.update(g, Pose2{1.0, 0.5, 0}, 40.0);
  EXPECT_EQ(out.state, ExploreState::kExploring);  // no second look-around
  EXPECT_NEAR(again.home().x, 0.5, 1e-9);          // home is where the run started
  EXPECT_DOUBLE_EQ(*again.start_time(), 3.0);
  std::ofstream(path) << "mbot-exploration-checkpoint 1\nt0 nan\nhome 0 0 0\n";
  EXPECT_FALSE(read_exploration_checkpoint(path, why));
  EXPECT_NE(why.find("not an exploration checkpoint"), std::string::npos);
  EXPECT_FALSE(read_exploration_checkpoint(path + "_missing", why));
}

}  // namespace
}  // namespace mbot::planning
