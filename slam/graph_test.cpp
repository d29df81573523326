// The pose graph, the branch-and-bound submap matcher and the graph back end on synthetic scenes
// with closed-form answers.
#include <gtest/gtest.h>

#include <cmath>

#include "slam/graph_backend.hpp"
#include "slam/pose_graph.hpp"
#include "slam/submap_matcher.hpp"
#include "slam/test_scenes.hpp"

namespace mbot::slam {
namespace {

using test::draw_wall;
using test::scan_from;

/// A square loop of side 4 m in 40 steps: the true poses, and odometry that turns 0.01 rad too
/// much at every step (the drift).
struct Loop {
  std::vector<Pose2> truth, odom;
  std::vector<Pose2> steps;  ///< measured relative motion
};
Loop square_loop() {
  Loop l;
  Pose2 t{0, 0, 0}, o{0, 0, 0};
  for (int side = 0; side < 4; ++side)
    for (int i = 0; i < 10; ++i) {
      l.truth.push_back(t), l.odom.push_back(o);
      const bool corner = i == 9;
      const Pose2 step{0.4, 0, corner ? kPi / 2 : 0};
      const Pose2 measured{0.4, 0, step.theta + 0.01};
      t = compose(t, step), o = compose(o, measured);
      l.steps.push_back(measured);
    }
  l.truth.push_back(t), l.odom.push_back(o);  // node 40: back at the start
  return l;
}

TEST(PoseGraph, ALoopClosureTakesTheDriftedEndBackToTheStart) {
  const Loop l = square_loop();
  PoseGraph g;
  for (const auto& p : l.odom) g.add_node(p);
  for (int i = 0; i + 1 < g.nodes(); ++i)
    g.add_edge({i, i + 1, l.steps[size_t(i)], sqrt_information(0.01, 0.01), false});
  const int end = g.nodes() - 1;
  ASSERT_GT(distance(g.pose(end), l.truth[size_t(end)]), 0.5);  // the drift is real
  // the end is seen to be exactly where the start is
  g.add_edge({0, end, Pose2{0, 0, 0}, sqrt_information(0.001, 0.001), true});
  const OptimizeSummary s = g.optimize();
  EXPECT_EQ(s.rejected, 0);
  EXPECT_LT(s.final_cost, s.initial_cost);
  // closed form: the end pose equals the start composed with the closure
  EXPECT_LT(distance(g.pose(end), Pose2{0, 0, 0}), 0.01);
  EXPECT_LT(std::abs(angle_diff(g.pose(end).theta, 0.0)), 0.01);
  // the drift is spread along the loop: the midpoint is far closer to the truth than odometry
  EXPECT_LT(distance(g.pose(20), l.truth[20]), 0.5 * distance(l.odom[20], l.truth[20]));
}

TEST(PoseGraph, AClosureTheGraphDisagreesWithIsTakenOut) {
  const Loop l = square_loop();
  PoseGraph g;
  for (const auto& p : l.truth) g.add_node(p);
  for (int i = 0; i + 1 < g.nodes(); ++i) {
    const Pose2 exact = relative(l.truth[size_t(i)], l.truth[size_t(i) + 1]);
    g.add_edge({i, i + 1, exact, sqrt_information(0.005, 0.005), false});
  }
  g.add_edge({0, 20, Pose2{1.5, 0.5, 0.3}, sqrt_information(0.05, 0.03), true});  // a false one
  const OptimizeSummary s = g.optimize();
  EXPECT_EQ(s.rejected, 1);
  for (int i = 0; i < g.nodes(); ++i) EXPECT_LT(distance(g.pose(i), l.truth[size_t(i)]), 0.01);
}

TEST(PoseGraph, AnEdgeToAMissingNodeThrows) {
  PoseGraph g;
  g.add_node({});
  EXPECT_THROW(g.add_edge({0, 1, {}, Eigen::Matrix3d::Identity(), false}), std::out_of_range);
}

/// 6 m x 5 m room with inner walls that make every pose unique.
OccupancyGrid room() {
  OccupancyGrid g(140, 120, 0.05, -3.5, -3.0, -100);
  draw_wall(g, -3, -2.5, 3, -2.5), draw_wall(g, 3, -2.5, 3, 2.5), draw_wall(g, 3, 2.5, -3, 2.5);
  draw_wall(g, -3, 2.5, -3, -2.5), draw_wall(g, 0.5, 0.5, 0.5, 2.5), draw_wall(g, -2, -1, -0.5, -1);
  draw_wall(g, 1.5, -2.5, 1.5, -1.5), draw_wall(g, -2.2, 1.0, -1.5, 1.6);
  return g;
}

TEST(SubmapMatcher, FindsAKnownOffsetWithinOneCell) {
  const OccupancyGrid g = room();
  const Pose2 truth{-0.6, 0.3, 0.4};
  const auto beams = scan_from(g, truth, 360);
  SubmapMatchOptions o;
  const SubmapMatcher m(g, o);
  // 0.45 m and 0.2 rad off: far outside what the local matcher finds, inside the window
  const SubmapMatch r = m.match(beams, Pose2{-0.25, 0.05, 0.6});
  ASSERT_TRUE(r.ok);
  EXPECT_FALSE(r.ambiguous);
  EXPECT_GT(r.score, 0.8);
  EXPECT_LT(distance(r.pose, truth), 0.05);
  EXPECT_LT(std::abs(angle_diff(r.pose.theta, truth.theta)), 0.02);
}

TEST(SubmapMatcher, NothingOutsideTheWindow) {
  const OccupancyGrid g = room();
  const auto beams = scan_from(g, Pose2{-0.6, 0.3, 0.4}, 360);
  SubmapMatchOptions o;
  o.window_xy = 0.3, o.window_theta = 0.1;
  const SubmapMatch r = SubmapMatcher(g, o).match(beams, Pose2{1.2, -0.9, -0.5});
  EXPECT_FALSE(r.ok);
}

TEST(SubmapMatcher, CountsTheBeamsThatCrossTheSubmapsWalls) {
  const OccupancyGrid g = room();
  const Pose2 truth{-0.6, 0.3, 0.4};
  const auto beams = scan_from(g, truth, 360);
  const SubmapMatcher m(g, SubmapMatchOptions{});
  EXPECT_LT(m.through_walls(beams, truth), 0.01);
  // 0.4 m toward the inner wall at x = 0.5: the beams that end on it now end beyond it
  const double shifted = m.through_walls(beams, Pose2{-0.2, 0.3, 0.4});
  EXPECT_GT(shifted, 0.05);
  EXPECT_LT(shifted, 0.6);
}

TEST(SubmapMatcher, RefusesALookAlikePlace) {
  // two equal rooms side by side, joined by a door: a scan in one fits the other as well
  OccupancyGrid g(200, 80, 0.05, -5.0, -2.0, -100);
  for (double x0 : {-4.0, 0.5}) {
    draw_wall(g, x0, -1.5, x0 + 3.5, -1.5), draw_wall(g, x0, 1.5, x0 + 3.5, 1.5);
    draw_wall(g, x0, -1.5, x0, 1.5), draw_wall(g, x0 + 3.5, -1.5, x0 + 3.5, 1.5);
    draw_wall(g, x0 + 1.0, -0.5, x0 + 2.0, -0.5);
  }
  // a scan short enough (2 m) that it sees only its own room
  const Pose2 truth{-2.5, 0.4, 0.0};
  const auto beams = scan_from(g, truth, 360, 2.0);
  SubmapMatchOptions o;
  o.window_xy = 5.0, o.window_theta = 0.1;
  const SubmapMatch r = SubmapMatcher(g, o).match(beams, truth);
  EXPECT_TRUE(r.ambiguous);
  EXPECT_FALSE(r.ok);
  EXPECT_GT(r.second_score, 0.9 * r.score);
  // the same scan with a window that holds one room only: accepted
  o.window_xy = 1.0;
  EXPECT_TRUE(SubmapMatcher(g, o).match(beams, truth).ok);
}

/// Drives b around room() once: a 4.8 m x 1.6 m rectangle in 0.2 m steps, turning on the spot at
/// the corners, the front end turning `drift` rad too much at every step and moved onto the graph
/// at each correction. Returns the number of corrections; truth and front end where they ended.
int drive_room_loop(GraphBackend& b, const OccupancyGrid& world, Pose2& truth, Pose2& front,
                    Pose2& odom, double drift = 0.004) {
  std::vector<Pose2> steps;
  for (int leg = 0; leg < 4; ++leg) {
    for (int i = 0; i < (leg % 2 == 0 ? 24 : 8); ++i) steps.push_back({0.2, 0, 0});
    steps.push_back({0, 0, kPi / 2});
  }
  truth = front = odom = {-2.4, -1.4, 0};
  int corrections = 0;
  for (const auto& step : steps) {
    b.add_node(0, front, scan_from(world, truth, 360));
    if (const auto t = b.take_correction()) front = compose(*t, front), ++corrections;
    truth = compose(truth, step);
    front = compose(front, Pose2{step.x, step.y, step.theta + drift});
    odom = compose(odom, Pose2{step.x, step.y, step.theta + drift});
  }
  b.add_node(0, front, scan_from(world, truth, 360));
  if (const auto t = b.take_correction()) front = compose(*t, front), ++corrections;
  return corrections;
}

GraphOptions room_loop_options() {
  GraphOptions o;
  o.enabled = true;
  o.submap_scans = 8, o.closure_every = 1, o.skip_recent_nodes = 20;
  // this front end drifts far more than an MBot's (2 deg per m): the loop-closure windows say so
  o.drift_xy_per_m = 0.2, o.drift_theta_per_m = 0.05;
  o.optimize_every_nodes = 5;
  return o;
}

TEST(GraphBackend, ClosesTheLoopAroundARoomAndCorrectsTheFrontEnd) {
  const OccupancyGrid world = room();
  GraphBackend b(room_loop_options(), world, MapperOptions{});
  Pose2 truth, front, odom;
  const int corrections = drive_room_loop(b, world, truth, front, odom);
  ASSERT_GT(distance(odom, truth), 0.3);  // without the graph the end would be this far off
  EXPECT_GT(b.stats().closures_accepted, 0);
  EXPECT_GT(corrections, 0);
  EXPECT_EQ(b.stats().closures_rejected, 0);
  EXPECT_LT(distance(b.trajectory().back().pose, truth), 0.05);
  EXPECT_LT(distance(front, truth), 0.05);  // the front end was moved onto the graph
}

/// Share of a's occupied cells with an occupied cell of b within one cell.
double occupied_near(const OccupancyGrid& a, const OccupancyGrid& b) {
  int n = 0, near = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      if (a.at(x, y) <= 0) continue;
      ++n;
      bool found = false;
      for (int dy = -1; dy <= 1 && !found; ++dy)
        for (int dx = -1; dx <= 1 && !found; ++dx)
          found = b.in_bounds(x + dx, y + dy) && b.at(x + dx, y + dy) > 0;
      near += found;
    }
  return n > 0 ? static_cast<double>(near) / n : 0.0;
}

TEST(GraphBackend, TheCorrectedMapFromTheSubmapsIsTheMapFromEveryScan) {
  const OccupancyGrid world = room();
  GraphOptions o = room_loop_options();
  GraphBackend from_submaps(o, world, MapperOptions{});
  o.render_from_submaps = false;
  GraphBackend from_scans(o, world, MapperOptions{});
  // a front end drifting 1 deg per m (an MBot's filter: far less): a submap moves rigidly
  // with its first node, so the drift inside it stays in the map (at 2 deg per m, 0.83 of its
  // wall cells are within a cell of the room's walls, against 0.94 from every scan)
  Pose2 truth, front, odom;
  ASSERT_GT(drive_room_loop(from_submaps, world, truth, front, odom, 0.002), 0);
  ASSERT_GT(drive_room_loop(from_scans, world, truth, front, odom, 0.002), 0);
  const OccupancyGrid a = from_submaps.render(), b = from_scans.render();
  // the walls where every scan drawn again puts them (0.993 / 0.999 of the cells here), and
  // near the room's (0.962 here; 0.999 from every scan)
  EXPECT_GT(occupied_near(a, b), 0.97);
  EXPECT_GT(occupied_near(b, a), 0.97);
  EXPECT_GT(occupied_near(a, world), 0.95);
  int free_a = 0, free_b = 0;
  for (size_t i = 0; i < a.cells.size(); ++i) free_a += a.cells[i] < 0, free_b += b.cells[i] < 0;
  EXPECT_NEAR(free_a, free_b, 0.03 * free_b);
}

/// A back end that has mapped the bottom of room() (two submaps) and then driven to the far
/// corner: the next nodes come back to the bottom with the front end off by `err`.
struct Revisit {
  GraphBackend b;
  const OccupancyGrid& world;
  explicit Revisit(const OccupancyGrid& w) : b(options(), w, MapperOptions{}), world(w) {
    for (int i = 0; i < 16; ++i) node({-2.4 + 0.1 * i, -1.4, 0}, {});
    for (int i = 0; i < 24; ++i) node({1.5 + 0.02 * i, 1.5, 0}, {});
  }
  static GraphOptions options() {
    GraphOptions o;
    o.enabled = true;
    o.submap_scans = 8, o.closure_every = 1, o.skip_recent_nodes = 20, o.search_radius = 1.5;
    o.optimize_every_nodes = 1000;
    // the old submaps are 9 m away along the graph: their drift window (0.55 m) is the whole
    // search window, a new loop
    o.match.window_xy = 0.5;
    return o;
  }
  void node(const Pose2& truth, const Pose2& err) {
    b.add_node(0, {truth.x + err.x, truth.y + err.y, truth.theta + err.theta},
               scan_from(world, truth, 360));
  }
};

TEST(GraphBackend, ALoopClosesAfterMinChainConsistentMatches) {
  const OccupancyGrid world = room();
  Revisit r(world);
  ASSERT_EQ(r.b.stats().closures_accepted, 0);
  const Pose2 err{0.15, 0.1, 0.03};
  r.node({-2.0, -1.4, 0}, err);
  r.node({-1.95, -1.4, 0}, err);
  EXPECT_EQ(r.b.stats().closures_accepted, 0);  // two matches: not yet a closure
  r.node({-1.9, -1.4, 0}, err);
  EXPECT_GE(r.b.stats().closures_accepted, 3);  // the third: the chain's matches all go in
  EXPECT_EQ(r.b.stats().closures_unconfirmed, 0);
}

TEST(GraphBackend, MatchesThatPutTheRobotInDifferentPlacesCloseNoLoop) {
  const OccupancyGrid world = room();
  Revisit r(world);
  r.node({-2.0, -1.4, 0}, {0.15, 0.1, 0.03});
  // the front end moved 0.05 m, the matches say 0.35 m: one of them is wrong
  r.node({-1.95, -1.4, 0}, {-0.15, 0.1, 0.03});
  r.node({-1.9, -1.4, 0}, {-0.15, 0.1, 0.03});
  EXPECT_EQ(r.b.stats().closures_accepted, 0);
  EXPECT_GT(r.b.stats().closures_unconfirmed, 0);
  r.node({-1.85, -1.4, 0}, {-0.15, 0.1, 0.03});  // three in a row agree again
  EXPECT_GT(r.b.stats().closures_accepted, 0);
}

}  // namespace
}  // namespace mbot::slam
