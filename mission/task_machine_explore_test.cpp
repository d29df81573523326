// Task 3 (explore) through the mission process's state machine and judge: the exploration
// drives and comes home, the machine is done with it; the judge wants home and the coverage.
#include <gtest/gtest.h>

#include <string>

#include "mission/mission_report.hpp"
#include "mission/task_machine.hpp"
#include "mission/test_rooms.hpp"

namespace mbot::mission {
namespace {

TaskSpec explore_task() {
  TaskSpec t;
  t.kind = TaskKind::kExplore;
  t.name = "explore";
  return t;
}

// Steps the machine for `seconds` at 100 Hz, the robot standing at the start; returns the paths
// it sent.
int run(TaskMachine& m, MachineInputs& in, double seconds) {
  int paths = 0;
  for (const double end = in.t_s + seconds; in.t_s < end; in.t_s += 0.01)
    paths += m.step(in).new_path ? 1 : 0;
  return paths;
}

TEST(TaskMachine, AnExploreTaskIsDoneWhenTheExplorationIsHomeAndFailsWithIt) {
  TaskMachine m(explore_task(), {}, {0, 0, 0}, {});
  m.set_map(test::walled_room());
  MachineInputs in;
  in.have_pose = true, in.spread_m = 0.01;
  EXPECT_EQ(run(m, in, 1.0), 0);  // the exploration drives, not the machine
  ASSERT_EQ(m.state(), MissionState::kExplore) << m.failure();
  m.exploration_done(true, "home");
  EXPECT_EQ(run(m, in, 0.02), 0);  // no pallet to fetch, no drive home of its own
  EXPECT_EQ(m.state(), MissionState::kDone) << m.failure();

  TaskMachine f(explore_task(), {}, {0, 0, 0}, {});
  f.set_map(test::walled_room());
  run(f, in, 0.1);
  f.exploration_done(false, "cannot plan home");
  run(f, in, 0.02);
  EXPECT_EQ(f.state(), MissionState::kFailed);
  EXPECT_NE(f.failure().find("cannot plan home"), std::string::npos) << f.failure();
}

TEST(JudgeTask, AnExploreTaskNeedsHomeAndTheCoverageOfSlamsMap) {
  sim::World w;
  w.name = "room";
  w.map = test::walled_room();
  w.start = {0, 0, 0};  // the start frame is the world's: SLAM's map is the true one
  TaskMachine m(explore_task(), {}, {0, 0, 0}, {});
  MachineInputs in;
  in.have_pose = true;
  run(m, in, 0.1);
  m.exploration_done(true, "home");
  run(m, in, 0.02);
  ASSERT_EQ(m.state(), MissionState::kDone);
  OccupancyGrid slam = w.map;
  JudgeInputs j;
  j.slam_map = &slam;
  TaskReport r;
  judge_task(explore_task(), w, m, j, r);
  EXPECT_TRUE(r.success) << r.failure;
  EXPECT_DOUBLE_EQ(r.coverage, 1.0);
  EXPECT_TRUE(r.unexplored.unseen.empty() && r.unexplored.walled.empty());

  for (int y = 0; y < 80; ++y)
    for (int x = 60; x < 80; ++x) slam.at(x, y) = 0;  // a quarter never seen
  TaskReport half;
  judge_task(explore_task(), w, m, j, half);
  EXPECT_FALSE(half.success);
  EXPECT_LT(half.coverage, 0.85);
  EXPECT_FALSE(half.unexplored.unseen.empty());
  EXPECT_NE(half.failure.find("coverage"), std::string::npos) << half.failure;

  slam = w.map;
  j.robot = {0.08, 0, 0};  // 0.08 m from home
  TaskReport away;
  judge_task(explore_task(), w, m, j, away);
  EXPECT_FALSE(away.success);
  EXPECT_NEAR(away.home_err_m, 0.08, 1e-12);
  EXPECT_NE(away.failure.find("home error 0.080 m"), std::string::npos) << away.failure;

  j.slam_map = nullptr;  // no map heard: nothing covered
  j.robot = {};
  TaskReport none;
  judge_task(explore_task(), w, m, j, none);
  EXPECT_FALSE(none.success);
  EXPECT_DOUBLE_EQ(none.coverage, 0.0);
}

}  // namespace
}  // namespace mbot::mission
