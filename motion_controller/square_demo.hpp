// The 1 m square demo's logic without the bus (`mbot_demo`, `./mbot launch square`): the path
// (loops of a square from the start), when to send it (after 2 s at rest for the gyro bias,
// resent each second until the controller confirms), when it is done (no motion for 1 s near the
// end, judged in sim time inside the tick so lockstep runs repeat exactly), and the report.
#pragma once

#include <string>
#include <vector>

#include "common/geometry.hpp"
#include "motion_controller/path_follower.hpp"
#include "sim/world.hpp"

namespace mbot::control {

class SquareDemo {
 public:
  SquareDemo(int loops, double size);
  const std::vector<Pose2>& path() const { return path_; }
  /// TRUE_POSE and ODOMETRY; a repeated stamp (a resent tick) is taken once.
  void on_truth(const TimedPose& p);
  void on_odometry(const TimedPose& p);
  void on_slam(const TimedPose& p) { source_.on_slam(p.pose, p.utime); }
  void on_collisions(int total) { collisions_ = total; }
  void on_motor_command(int64_t utime, double v, double w);
  /// Returns true the first time the controller confirms the path.
  bool on_path_confirmed();
  /// A clock tick; true when the path is to be sent now (the caller sends path() stamped now).
  bool on_tick(int64_t utime);

  bool done() const { return done_; }
  bool confirmed() const { return got_ack_; }
  int64_t now_us() const { return now_; }
  /// Sim time since the path first went out (s); 0 before.
  double elapsed_s() const { return t_first_ >= 0 ? (now_ - t_first_) * 1e-6 : 0.0; }
  const Pose2& odometry() const { return odom_last_; }
  int collisions() const { return collisions_; }
  bool success() const { return done_ && collisions_ == 0; }
  /// Writes dir/report.json and dir/path.png; prints the summary line.
  void write(const std::string& dir, const sim::World& world) const;

 private:
  int loops_;
  double size_;
  std::vector<Pose2> path_, poly_;
  std::vector<double> tx_, ty_, ox_, oy_, track_err_;
  Pose2 start_, odom_last_, truth_last_;
  bool have_start_ = false, got_ack_ = false, moving_ = false, done_ = false;
  int collisions_ = 0;
  int64_t now_ = 0, t_first_ = -1, last_motion_ = 0, last_send_ = -10'000'000;
  int64_t last_truth_utime_ = -1, last_odom_utime_ = -1;
  PoseSource source_;
};

}  // namespace mbot::control
