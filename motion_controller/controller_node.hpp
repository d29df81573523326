// The motion controller process's logic without the bus: a new path is applied at the first
// ODOMETRY later than its stamp (so in lockstep the start tick does not depend on which of the
// two messages arrived first); each ODOMETRY is one control step on the SLAM-corrected pose; a
// clock tick without fresh odometry stops the robot once. Each command's speed is capped by the
// lidar guard (scan_guard.hpp) on the scans and the odometry.
#pragma once

#include <optional>
#include <vector>

#include "common/odometry_continuity.hpp"
#include "common/time_guard.hpp"
#include "motion_controller/path_follower.hpp"

namespace mbot::control {

class ControllerNode {
 public:
  explicit ControllerNode(const FollowerOptions& o)
      : o_(o), follower_(o), source_(o.stale_timeout_s, o.stale_timeout_s), guard_(o.guard) {}
  /// A path arrived (stamped utime). Returns true when it is empty: stop now.
  bool on_path(std::vector<Pose2> path, int64_t utime);
  void on_slam(const TimedPose& p) { source_.on_slam(p.pose, p.utime); }
  /// A lidar scan, for the guard.
  void on_scan(const LaserScan& scan) { guard_.on_scan(scan); }
  /// The clock; true when the pose went stale during a path: stop (reported once).
  bool on_tick(int64_t utime);
  /// One control step at utime (odometry: nullopt when the message was unusable). The same
  /// stamp again is not a second step: it returns the command of the first.
  Command on_odometry(int64_t utime, std::optional<Pose2> odometry);
  /// True when the guard cut the last step's speed (something in the way).
  bool guarded() const { return guarded_; }
  /// True once when the path was completed by the last step.
  bool just_completed() const { return follower_.done() && !was_done_before_; }
  int64_t now_us() const { return now_; }
  /// Whether the last step's command should go out: while following a path and for
  /// idle_command_s after it (stops), not when idle longer (someone else may be driving).
  bool commanding() const {
    return now_ - last_active_us_ <= static_cast<int64_t>(o_.idle_command_s * 1e6);
  }
  const FollowerOptions& options() const { return o_; }
  /// Where the follower steers now (the waypoint or the lookahead point), map frame; none when
  /// idle.
  std::optional<Pose2> target() const { return follower_.target(); }

 private:
  FollowerOptions o_;
  PathFollower follower_;
  PoseSource source_;
  ScanGuard guard_;
  OdometryContinuity odometry_;  // a restarted board's odometry continued from the last pose
  std::optional<std::vector<Pose2>> pending_;
  int64_t now_ = 0, pending_utime_ = 0, last_active_us_ = 0;
  int64_t last_step_utime_ = -1;  // the last ODOMETRY stepped on
  Command last_;                  // and its command
  TimeGuard clock_;  // MBOT_TIMESYNC and ODOMETRY stamps: one bad stamp cannot move now_
  bool guarded_ = false, stale_reported_ = false, was_done_ = true, was_done_before_ = true;
};

}  // namespace mbot::control
