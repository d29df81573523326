// The conversion layer between LCM messages and our own types, for the messages every component
// shares (poses, odometry, lidar scans). Every check on an incoming message lives here, once,
// whichever path it comes by (bus, log file, in-process). Component-specific messages convert in
// their component's *_lcm files (slam/slam_lcm.hpp, planning/planning_lcm.hpp, ...).
#pragma once

#include <mbot_lcm_msgs/lidar_t.hpp>
#include <mbot_lcm_msgs/odometry_t.hpp>
#include <mbot_lcm_msgs/pose_xyt_t.hpp>
#include <mbot_lcm_msgs/robot_path_t.hpp>
#include <stdexcept>

#include "common/bus_lcm.hpp"
#include "common/geometry.hpp"
#include "common/laser_scan.hpp"

namespace mbot {

/// Times a message may carry: within 2^53 us (285 years) of the epoch, so that differences of
/// two never overflow (a corrupt or fuzzed utime near 2^63 is refused, not computed with).
constexpr int64_t kMaxUtime = int64_t{1} << 53;
inline bool utime_ok(int64_t t) { return t > -kMaxUtime && t < kMaxUtime; }

/// MessageError for a non-finite pose or a utime out of range.
TimedPose from_lcm(const mbot_lcm_msgs::pose_xyt_t& m);
TimedPose from_lcm(const mbot_lcm_msgs::odometry_t& m);
/// Outgoing poses: to_lcm<mbot_lcm_msgs::pose_xyt_t>(p) or to_lcm<mbot_lcm_msgs::odometry_t>(p).
template <class Msg>
Msg to_lcm(const TimedPose& p) {
  Msg m{};
  m.utime = p.utime;
  m.x = static_cast<float>(p.pose.x);
  m.y = static_cast<float>(p.pose.y);
  m.theta = static_cast<float>(p.pose.theta);
  return m;
}

/// Throws MessageError when num_ranges does not match the arrays or utime is out of range.
/// Per-beam times that are missing, out of range or go backwards are dropped (the scan counts as
/// instantaneous); so are intensities of the wrong length.
LaserScan from_lcm(const mbot_lcm_msgs::lidar_t& m);
mbot_lcm_msgs::lidar_t to_lcm(const LaserScan& s);

/// Waypoints of a path (CONTROLLER_PATH); MessageError for a non-finite waypoint or a
/// path_length that does not match.
std::vector<Pose2> from_lcm(const mbot_lcm_msgs::robot_path_t& m);
mbot_lcm_msgs::robot_path_t to_lcm(const std::vector<Pose2>& path, int64_t utime);

}  // namespace mbot
