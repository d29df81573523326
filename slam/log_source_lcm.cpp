// LCM log source for replay (see log_source_lcm.hpp).
#include "slam/log_source_lcm.hpp"

#include <mbot_lcm_msgs/lidar_t.hpp>
#include <mbot_lcm_msgs/mbot_imu_t.hpp>
#include <mbot_lcm_msgs/odometry_t.hpp>
#include <mbot_lcm_msgs/pose_xyt_t.hpp>

#include "common/clock_align.hpp"
#include "common/messages_lcm.hpp"
#include "common/trajectory.hpp"

namespace mbot::slam {

SensorLog read_lcm_log(const std::string& path, const ChannelNames& name) {
  SensorLog log;
  ClockSamples clocks;
  std::vector<HeadingSample> odo_h, gyro;
  LogReader r(path);
  while (auto ev = r.next()) {
    if (ev->channel == name("TRUE_POSE")) {
      if (auto m = decode_as<mbot_lcm_msgs::pose_xyt_t>(*ev)) {
        log.truth.push_back(from_lcm(*m));
        clocks.reference_lag.push_back(static_cast<double>(ev->timestamp - m->utime));
      }
    } else if (ev->channel == name("ODOMETRY")) {
      if (auto m = decode_as<mbot_lcm_msgs::odometry_t>(*ev)) {
        clocks.robot_lag.push_back(static_cast<double>(ev->timestamp - m->utime));
        odo_h.push_back({m->utime, m->theta});
        log.events.emplace_back(from_lcm(*m));
      } else {
        ++log.bad_messages;
      }
    } else if (ev->channel == name("LIDAR")) {
      auto m = decode_as<mbot_lcm_msgs::lidar_t>(*ev);
      try {
        if (!m) throw MessageError("undecodable");
        log.events.emplace_back(from_lcm(*m));
      } catch (const MessageError&) {
        ++log.bad_messages;
      }
    } else if (ev->channel == name("MBOT_IMU")) {
      if (auto m = decode_as<mbot_lcm_msgs::mbot_imu_t>(*ev))
        gyro.push_back({m->utime, m->gyro[2]});
    } else if (ev->channel == name("SLAM_POSE")) {
      if (auto m = decode_as<mbot_lcm_msgs::pose_xyt_t>(*ev)) log.log_slam.push_back(from_lcm(*m));
    }
  }
  sort_by_time(log.truth);
  for (const auto& t : log.truth) clocks.reference_heading.push_back({t.utime, t.pose.theta});
  std::sort(odo_h.begin(), odo_h.end(), [](auto& a, auto& b) { return a.utime < b.utime; });
  clocks.robot_heading = odo_h;
  // Prefer the gyro: it sees the rotation when it happens.
  if (gyro.size() > 20 && log.truth.size() > 20)
    clocks.robot_heading = integrate_gyro(gyro, gyro_scale_to_rad(gyro, clocks.reference_heading));
  log.clock_offset = align_clocks(clocks);
  return log;
}

}  // namespace mbot::slam
