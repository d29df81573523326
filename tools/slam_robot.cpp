// In-process simulated robot with SLAM in the loop.
#include "tools/slam_robot.hpp"

#include "tools/eval_common.hpp"

namespace mbot::tools {

SlamRobot::SlamRobot(const sim::World& world, uint64_t seed, const slam::SlamOptions& options)
    : sim_(world, sim::SimConfig{}, seed), fw_(sim_firmware_config()), slam_([&] {
        slam::SlamOptions o = options;
        o.seed = seed;
        return o;
      }()) {}

void SlamRobot::sense() {
  const int64_t now = sim_.now_us();
  fw::FirmwareInputs in;
  in.now_us = now;
  in.ticks[0] = sim_.ticks(0);
  in.ticks[1] = sim_.ticks(1);
  in.imu.gyro_z = sim_.imu().gyro[2];
  in.imu.valid = true;
  out_ = fw_.step(in);
  const auto& op = fw_.odometry().pose();
  const Pose2 odom{op.x, op.y, op.theta};
  slam_.add_odometry(now, odom);
  source_.on_odometry(odom, now);
}

std::optional<slam::SlamUpdate> SlamRobot::act(const control::Command& c) {
  const int64_t now = sim_.now_us();
  fw_.set_command(static_cast<float>(c.v), static_cast<float>(c.w), now);
  sim_.set_pwm(out_.pwm[0], out_.pwm[1]);
  sim_.advance_to(now + kTickUs);
  auto scan = sim_.take_scan();
  if (!scan) return std::nullopt;
  slam::LaserScan ls;
  ls.utime = scan->utime;
  ls.ranges = scan->ranges;
  ls.thetas = scan->thetas;
  ls.times = scan->times;
  // the odometry of the current tick covers the scan's last beam (taken before now + tick)
  const auto u = slam_.add_scan(ls);
  source_.on_slam(u.pose, u.utime);
  return u;
}

}  // namespace mbot::tools
