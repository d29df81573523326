// The motion planning server's logic (planning_server.hpp) and the mission judgement
// (mission.hpp) on small synthetic rooms.
#include "planning/planning_server.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "planning/mission.hpp"

namespace mbot::planning {
namespace {

/// 2 m x 1 m room on 5 cm cells: walls at the border, free inside.
OccupancyGrid room() {
  OccupancyGrid g(40, 20, 0.05, 0, 0, -100);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 40; ++x)
      if (x == 0 || y == 0 || x == 39 || y == 19) g.at(x, y) = 100;
  return g;
}

PlannerOptions small() {
  PlannerOptions o;
  o.robot_radius = 0.1;
  return o;
}

TEST(PlanningServer, SaysWhatIsMissing) {
  PlanningServer s(small());
  EXPECT_NE(s.plan({1, 0.5, 0}, "MAP", "POSE").reason.find("no map yet"), std::string::npos);
  s.set_map(room());
  EXPECT_NE(s.plan({1, 0.5, 0}, "MAP", "POSE").reason.find("nothing received on POSE"),
            std::string::npos);
  s.set_pose({0.5, 0.5, 0});
  EXPECT_EQ(s.plan({NAN, 0.5, 0}).reason, "goal is not finite");
  EXPECT_EQ(s.plan({5, 0.5, 0}).reason, "goal outside the map");
  EXPECT_FALSE(s.plan({1.0, 0.06, 0}).found);  // in collision with the wall
}

TEST(PlanningServer, PlansFromThePoseToTheGoalWithClearance) {
  PlanningServer s(small());
  EXPECT_FALSE(s.set_map(room()));
  s.set_pose({0.3, 0.5, 0});
  const auto a = s.plan({1.7, 0.5, 1.0});
  ASSERT_TRUE(a.found) << a.reason;
  EXPECT_EQ(a.reason, "ok");
  EXPECT_DOUBLE_EQ(a.path.front().x, 0.3);
  EXPECT_DOUBLE_EQ(a.path.back().theta, 1.0);  // the goal's heading at the end
  EXPECT_GE(a.min_clearance_m, 0.1);
  OccupancyGrid bigger(50, 20, 0.05, 0, 0, -100);
  EXPECT_TRUE(s.set_map(bigger));  // a map of another size is reported
}

TEST(Mission, CoverageIsTheKnownShareOfTheReachableFreeSpace) {
  const auto truth = room();
  const Pose2 start{0.5, 0.5, 0};
  auto slam = truth;  // the SLAM map is in the start frame: the same grid, shifted by the start
  slam.origin_x = slam.origin_y = -0.5;
  EXPECT_DOUBLE_EQ(explored_coverage(truth, start, slam, 0.05), 1.0);
  for (int y = 0; y < 20; ++y)
    for (int x = 20; x < 40; ++x) slam.at(x, y) = 0;  // the right half unknown
  const double c = explored_coverage(truth, start, slam, 0.05);
  EXPECT_GT(c, 0.4);
  EXPECT_LT(c, 0.6);
  // the cells counted against it are the ones made unknown, in the true map's frame
  auto u = unexplored_cells(truth, start, slam, 0.05);
  ASSERT_FALSE(u.unseen.empty());
  EXPECT_TRUE(u.walled.empty());
  for (const auto& [x, y] : u.unseen) EXPECT_GT(x, 1.0) << x;  // cells 20-39: x from 1.025 m
  auto none = slam;
  for (auto& v : none.cells) v = 0;  // nothing known: every reachable cell is missed
  const auto all = unexplored_cells(truth, start, none, 0.05).unseen.size();
  EXPECT_DOUBLE_EQ(explored_coverage(truth, start, none, 0.05), 0.0);
  EXPECT_DOUBLE_EQ(static_cast<double>(u.unseen.size()),
                   std::round((1.0 - c) * static_cast<double>(all)));
  // a wall drawn across free space (a drifted pose's) is missed too, and told apart
  for (int y = 0; y < 20; ++y) slam.at(10, y) = 100;
  u = unexplored_cells(truth, start, slam, 0.05);
  ASSERT_FALSE(u.walled.empty());
  for (const auto& [x, y] : u.walled) EXPECT_NEAR(x, 0.525, 1e-9);
  EXPECT_LT(explored_coverage(truth, start, slam, 0.05), c);
}

}  // namespace
}  // namespace mbot::planning
