#include "evals/sim_robot.hpp"

#include <gtest/gtest.h>

#include "evals/eval_common.hpp"
#include "sim/world.hpp"

namespace mbot::evals {
namespace {

// SLAM processes a scan only once the odometry covers its last beam, as the slam process waits
// for it: a scan finishes during act()'s physics step, after sense() gave that tick's odometry,
// so it is processed in the next tick. Taken at once, its last beams and its reference pose had
// the odometry of before they were measured (up to a tick: 0.015 rad at 1.5 rad/s).
TEST(SimRobot, AScanIsProcessedOnceTheOdometryCoversIt) {
  SimRobotConfig rc;
  rc.fw = sim_firmware_config();
  rc.seed = 3;
  rc.slam = slam::SlamOptions{};
  SimRobot robot(sim::default_world(), rc);
  int updates = 0;
  int64_t last_odometry = 0;
  while (robot.time_s() < 6.0) {
    robot.sense();
    last_odometry = robot.now_us();
    const control::Command turn{0.0, robot.time_s() > 1.0 ? 1.5 : 0.0};
    if (const auto u = robot.act(turn)) {
      ++updates;
      EXPECT_LE(u->utime, last_odometry) << "scan " << updates;
    }
  }
  EXPECT_GE(updates, 40);  // 8 Hz for 6 s, less the first tick's
}

// The lidar guard in the loop: a path straight through a wall (a map that is wrong, a pose that
// drifted) stops the robot short of the wall, where without the guard it drives into it.
sim::World walled_room() {
  sim::World w;
  w.name = "wall ahead";
  w.map = OccupancyGrid(80, 60, 0.05, -1.0, -1.5, -100);
  sim::draw_wall(w.map, -1.0, -1.5, 3.0, -1.5, 0.05);
  sim::draw_wall(w.map, -1.0, 1.5, 3.0, 1.5, 0.05);
  sim::draw_wall(w.map, -1.0, -1.5, -1.0, 1.5, 0.05);
  sim::draw_wall(w.map, 1.0, -1.5, 1.0, 1.5, 0.05);  // across the path
  w.start = {0, 0, 0};
  return w;
}

int contacts_driving_into_the_wall(bool guard, double* stopped_at) {
  SimRobotConfig rc;
  rc.fw = sim_firmware_config();
  rc.seed = 5;
  rc.ctrl.guard.enabled = guard;
  SimRobot robot(walled_room(), rc);
  control::PathFollower follower(rc.ctrl);
  follower.set_path({{0, 0, 0}, {2.0, 0, 0}});
  while (robot.time_s() < 10.0) {
    robot.sense();
    Pose2 pose;
    control::Command c;
    if (robot.pose(pose)) c = robot.guarded(follower.update(pose));
    robot.act(c);
  }
  *stopped_at = robot.sim().true_pose().x;
  return robot.sim().collisions();
}

TEST(SimRobot, TheLidarGuardStopsAPathThroughAWallShortOfIt) {
  double x = 0;
  EXPECT_GT(contacts_driving_into_the_wall(false, &x), 0);  // the path goes through the wall
  EXPECT_EQ(contacts_driving_into_the_wall(true, &x), 0);
  const auto map = walled_room().map;
  int cx = map.cell_x(0.0);
  while (map.at(cx, map.cell_y(0.0)) <= 0) ++cx;
  const double touching = map.origin_x + cx * map.resolution - 0.1;  // the wall's face - the body
  // stopped at least the margin (0.02 m) short of touching; the nearest of the beams' 2.2 cm
  // range noise keeps it a few cm more
  EXPECT_LT(x, touching - 0.02 + 0.005);
  EXPECT_GT(x, touching - 0.08);
}

}  // namespace
}  // namespace mbot::evals
