// A last line of defence against driving into what the lidar sees, whatever the map and the pose
// say: the forward (or backward) speed is capped so that the robot can still stop short of the
// nearest scan point in the band its circular body would sweep, `margin` before touching it.
// Turning in place is never limited (the body is a circle about the axle).
//
// Points are kept in the odometry frame, each beam placed from the odometry pose at its own time,
// so they stay where they were as the robot moves between scans. The lidar sees nothing nearer
// than its minimum range (0.15 m on an RPLidar, 5 cm beyond a 0.1 m body): points seen before
// are remembered while they are inside that blind zone, until a beam goes past one (what was
// there has moved); beyond it every scan replaces the last.
#pragma once

#include <cstdint>
#include <deque>
#include <vector>

#include "common/geometry.hpp"
#include "common/laser_scan.hpp"

namespace mbot::control {

struct GuardOptions {
  bool enabled = true;
  double radius = 0.10;      ///< m: the body's radius about the axle (the MBot's)
  double margin = 0.02;      ///< m: kept between the body and a point in its way
  double decel = 1.0;        ///< m/s^2 the robot is assumed to brake at
  double latency_s = 0.1;    ///< s from a command to the wheels following it
  double min_range = 0.15;   ///< m: the lidar's blind zone (the RPLidar's minimum range)
  double lidar_x = 0.0;      ///< m: the lidar ahead of the axle
  double angle_sign = -1.0;  ///< world angle = theta + angle_sign * beam angle (RPLidar: -1)
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

class ScanGuard {
 public:
  explicit ScanGuard(const GuardOptions& o = {});
  /// Odometry in time order (its frame is the one the points are kept in).
  void on_odometry(int64_t utime, const Pose2& odom);
  /// A scan: its beams placed from the odometry at their times (the nearest pose outside the
  /// odometry received). Non-finite or too short ranges are ignored.
  void on_scan(const LaserScan& scan);
  /// The forward speed v (m/s, negative: backward) capped by what is in the way at the latest
  /// odometry pose; v itself when disabled or nothing is near.
  double cap_v(double v) const;
  /// m the body can move forward (backward: false) before touching a point; +inf if none.
  double free_distance(bool forward) const;
  /// The speed the guard allows with `free` m left before touching.
  double speed_cap(double free) const;
  size_t points() const { return points_.size(); }

 private:
  Pose2 odometry_at(int64_t utime) const;
  GuardOptions o_;
  std::deque<TimedPose> odom_;   // the last second of odometry
  struct Point {
    double x, y;
  };
  std::vector<Point> points_;    // scan points in the odometry frame
  static constexpr size_t kMaxRemembered = 4096;
};

}  // namespace mbot::control
