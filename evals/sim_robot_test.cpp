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

}  // namespace
}  // namespace mbot::evals
