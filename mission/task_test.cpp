// Task files: parsing, the errors a user sees, and the worlds seeds make of them.
#include "mission/task.hpp"

#include <gtest/gtest.h>

#include "planning/astar.hpp"

namespace mbot::mission {
namespace {

const char* kRoom = R"(name = "room"
[map]
size = [4.0, 4.0]
origin = [-2.0, -2.0]
resolution = 0.05
wall_thickness = 0.10
walls = [[-1.8, -1.8, 1.8, -1.8], [1.8, -1.8, 1.8, 1.8], [1.8, 1.8, -1.8, 1.8], [-1.8, 1.8, -1.8, -1.8]]
[start]
pose = [-1.2, -1.2, 0.0]
[[pallets]]
id = 1
pose = [0.5, 0.5, 0.0]
[[zones]]
name = "drop"
center = [1.2, -1.2]
size = [0.5, 0.5]
)";

TEST(Task, ANavigateTaskReadsItsWaypointsAndResolvesItsWorld) {
  const auto t = parse_task("task = 1\nworld = \"w.toml\"\nwaypoints = [[1, 2], [3, 4, 1.5]]\n",
                            "/a/b", "t1.toml");
  EXPECT_EQ(t.kind, TaskKind::kNavigate);
  EXPECT_EQ(t.name, "t1");
  EXPECT_EQ(t.world_path, "/a/b/w.toml");
  ASSERT_EQ(t.waypoints.size(), 2u);
  EXPECT_DOUBLE_EQ(t.waypoints[1].theta, 1.5);
  EXPECT_DOUBLE_EQ(t.time_limit_s, 180);
  EXPECT_TRUE(t.map_given);
}

TEST(Task, APatrolVisitsItsWaypointsLapAfterLapWithTheLimitPerLap) {
  const auto t =
      parse_task("task = 1\nlaps = 3\ntime_limit_s = 100\nwaypoints = [[1, 2], [3, 4]]\n", ".",
                 "patrol.toml");
  EXPECT_EQ(t.laps, 3);
  ASSERT_EQ(t.waypoints.size(), 6u);
  EXPECT_DOUBLE_EQ(t.waypoints[2].x, 1);
  EXPECT_DOUBLE_EQ(t.waypoints[5].y, 4);
  EXPECT_DOUBLE_EQ(t.time_limit_s, 300);
}

TEST(Task, BadFilesAreRefusedWithTheFileAndTheProblem) {
  auto msg = [](const std::string& text) {
    try {
      parse_task(text, ".", "bad.toml");
    } catch (const TaskError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(msg("task = 7\n").find("bad.toml: 'task' must be 1"), std::string::npos);
  EXPECT_NE(msg("task = 1\n").find("needs 'waypoints'"), std::string::npos);
  EXPECT_NE(msg("task = 1\nwaypoints = [[1]]\n").find("[x, y]"), std::string::npos);
  EXPECT_NE(msg("task = 1\nwaypoints = [[1, nan]]\n").find("finite"), std::string::npos);
  EXPECT_NE(msg("task = 2\n").find("[search]"), std::string::npos);
  EXPECT_NE(msg("task = 2\n[search]\nregion = [1, 1, 0, 2]\n").find("x0 < x1"), std::string::npos);
  EXPECT_NE(msg("task = 1\ntime_limit_s = -3\nwaypoints = [[0, 0]]\n").find("time_limit_s"),
            std::string::npos);
  EXPECT_NE(msg("task = [").find("bad.toml"), std::string::npos);
  EXPECT_NE(msg("task = 1\nlaps = 2.5\nwaypoints = [[0, 0]]\n").find("whole"), std::string::npos);
  EXPECT_NE(msg("task = 1\nlaps = 0\nwaypoints = [[0, 0]]\n").find("'laps'"), std::string::npos);
  EXPECT_NE(msg("task = 1\nlaps = 90000\nwaypoints = [[0, 0], [1, 1]]\n").find("at most"),
            std::string::npos);
  EXPECT_NE(msg("task = 3\nlaps = 2\n").find("task 1"), std::string::npos);
  EXPECT_NE(msg("task = 4\n").find("needs 'spots'"), std::string::npos);
  EXPECT_NE(msg("task = 4\nspots = [[1, 2], [3, 4]]\n").find("3 numbers"), std::string::npos);
  EXPECT_THROW(load_task("/nonexistent/task.toml"), TaskError);
}

TEST(Task, SeedOneIsTheFileAndOtherSeedsPlaceThePalletInTheSearchRegion) {
  const auto base = sim::parse_world(kRoom, ".", "room");
  auto t = parse_task(
      "task = 2\nstart_known = false\n[start]\njitter_m = 0.2\njitter_deg = 180\n[search]\n"
      "region = [-0.5, -0.5, 1.0, 1.0]\nplace_pallets = true\n",
      ".", "t2.toml");
  const auto w1 = task_world(t, base, 1);
  EXPECT_DOUBLE_EQ(w1.pallets[0].pose.x, 0.5);
  EXPECT_DOUBLE_EQ(w1.start.x, -1.2);
  bool moved = false;
  for (uint64_t seed = 2; seed < 12; ++seed) {
    const auto w = task_world(t, base, seed);
    const auto& p = w.pallets[0].pose;
    EXPECT_TRUE(t.search->contains(p.x, p.y));
    EXPECT_LE(std::hypot(w.start.x + 1.2, w.start.y + 1.2), 0.2 * std::sqrt(2) + 1e-9);
    moved = moved || std::abs(p.x - 0.5) > 1e-6;
    const auto again = task_world(t, base, seed);  // deterministic
    EXPECT_DOUBLE_EQ(again.pallets[0].pose.y, p.y);
  }
  EXPECT_TRUE(moved);
  t.zone = "nowhere";
  EXPECT_THROW(task_world(t, base, 1), TaskError);
}

}  // namespace
}  // namespace mbot::mission
