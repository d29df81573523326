// Path following for a differential-drive robot.
//
// RTR (the BotLab report, Sec. II.A.3): for each waypoint, turn to face it, drive to it, then turn
// to its heading; P control (forward Kp 1, turn Kp 3) with capped outputs. While driving, the
// heading keeps being corrected toward the waypoint so the robot stays on the segment.
// Smooth: a pure-pursuit carrot on the path, so intermediate waypoints are passed without stopping;
// only the last one is approached with P control and its final heading turned to.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/geometry.hpp"
#include "motion_controller/scan_guard.hpp"

namespace mbot::control {

enum class Mode { kRtr, kSmooth };

struct FollowerOptions {
  Mode mode = Mode::kRtr;
  double kp_forward = 1.0;  ///< (m/s) per m of distance
  double kp_turn = 3.0;     ///< (rad/s) per rad of heading error
  double max_v = 0.3;       ///< m/s cap
  double max_w = kPi / 2;   ///< rad/s cap
  double min_v = 0.03;      ///< floor while driving, so the P law reaches the tolerance
  double min_w = 0.25;      ///< floor while turning: below it the wheels sit in the motor deadband
  double pos_tolerance = 0.02;      ///< m: waypoint reached
  double turn_tolerance = 0.03;     ///< rad: facing the waypoint, start driving
  double heading_tolerance = 0.03;  ///< rad: final heading reached
  double drive_realign = 0.5;    ///< rad: if the bearing drifts past this while driving, turn again
  bool final_heading = true;     ///< turn to each waypoint's theta (RTR) / the last one (smooth)
  double lookahead = 0.25;       ///< m, smooth mode carrot distance
  double stale_timeout_s = 0.5;  ///< s without odometry (or SLAM pose) before the pose is stale
  /// s of stop commands after a path ends (or before the first); then the controller is quiet
  /// (the firmware's watchdog holds the motors stopped) and another source may drive the robot:
  /// a person with the viewer's keyboard, mbot_send drive.
  double idle_command_s = 1.0;
  /// The lidar guard the controller applies to the follower's commands (scan_guard.hpp).
  GuardOptions guard;
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

struct Command {
  double v = 0.0, w = 0.0;
};

enum class Phase { kIdle, kTurn, kDrive, kFinalTurn, kDone };
const char* phase_name(Phase p);

class PathFollower {
 public:
  explicit PathFollower(const FollowerOptions& o = {});
  /// A new path replaces the old one; an empty path stops the robot.
  void set_path(const std::vector<Pose2>& path);
  Command update(const Pose2& pose);
  Phase phase() const { return phase_; }
  bool done() const { return phase_ == Phase::kDone || phase_ == Phase::kIdle; }
  size_t target_index() const { return idx_; }
  /// Where it is steering now: the waypoint (RTR) or the lookahead point (smooth); none when done.
  std::optional<Pose2> target() const;
  const std::vector<Pose2>& path() const { return path_; }
  const FollowerOptions& options() const { return o_; }

 private:
  Command update_rtr(const Pose2& pose);
  Command update_smooth(const Pose2& pose);
  Command turn_to(double err) const;
  FollowerOptions o_;
  std::vector<Pose2> path_;
  size_t idx_ = 0;
  Phase phase_ = Phase::kIdle;
  size_t seg_ = 0;               // smooth: current segment
  std::optional<Pose2> carrot_;  // smooth: the last lookahead point
};

/// Distance from a point to a polyline (cross-track error).
double distance_to_path(const std::vector<Pose2>& path, double x, double y);

/// Chooses the controller's pose: SLAM_POSE (map frame) while it is fresh, else odometry carried
/// into the map frame by the last SLAM correction (identity before any SLAM pose arrives).
class PoseSource {
 public:
  PoseSource(double slam_timeout_s, double odom_timeout_s)
      : slam_timeout_us_(static_cast<int64_t>(slam_timeout_s * 1e6)),
        odom_timeout_us_(static_cast<int64_t>(odom_timeout_s * 1e6)) {}
  void on_odometry(const Pose2& p, int64_t utime);
  void on_slam(const Pose2& p, int64_t utime);
  /// Pose in the map frame, or false when odometry is stale at `now`.
  bool pose(int64_t now, Pose2& out) const;
  bool slam_fresh(int64_t now) const { return have_slam_ && now - slam_utime_ <= slam_timeout_us_; }
  bool odom_fresh(int64_t now) const { return have_odom_ && now - odom_utime_ <= odom_timeout_us_; }

 private:
  int64_t slam_timeout_us_, odom_timeout_us_;
  bool have_odom_ = false, have_slam_ = false;
  Pose2 odom_, slam_;
  int64_t odom_utime_ = 0, slam_utime_ = 0;
  Pose2 map_from_odom_;  // correction: map pose = map_from_odom (+) odom pose
};

}  // namespace mbot::control
