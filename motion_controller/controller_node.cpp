// The motion controller process's logic (see controller_node.hpp).
#include "motion_controller/controller_node.hpp"

namespace mbot::control {

bool ControllerNode::on_path(std::vector<Pose2> path, int64_t utime) {
  if (path.empty()) {
    follower_.set_path({});
    pending_.reset();
    last_active_us_ = now_;  // stop commands for idle_command_s
    return true;
  }
  pending_ = std::move(path);
  pending_utime_ = utime;
  return false;
}

bool ControllerNode::on_tick(int64_t utime) {
  if (!clock_.accept(utime)) return false;
  now_ = std::max(now_, utime);
  if (!source_.odom_fresh(now_) && !follower_.done() && !stale_reported_) {
    stale_reported_ = true;
    return true;
  }
  return false;
}

Command ControllerNode::on_odometry(int64_t utime, std::optional<Pose2> odometry) {
  // The same ODOMETRY again: the simulator resends a tick while a participant is slow to
  // acknowledge it (500 ms of wall time, under load), or a message was duplicated. One step per
  // stamp, so a lockstep run does not depend on the machine's load; the repeat gets its command.
  if (odometry && utime == last_step_utime_) {
    was_done_before_ = was_done_;
    return last_;
  }
  if (clock_.accept(utime)) {
    now_ = std::max(now_, utime);
  } else {  // a stamp far off the clock: not a pose to go by; the step runs at the clock's time
    odometry.reset();
    utime = now_;
  }
  if (odometry) {
    last_step_utime_ = utime;
    const Pose2 continued = odometry_.on_odometry(utime, *odometry);
    source_.on_odometry(continued, utime);
    guard_.on_odometry(utime, continued);
    stale_reported_ = false;
  }
  if (pending_ && (utime > pending_utime_ || pending_utime_ - utime > 1'000'000)) {
    follower_.set_path(*pending_);
    pending_.reset();
  }
  Pose2 pose;
  Command c;
  if (source_.pose(now_, pose)) c = follower_.update(pose);
  const double v = guard_.cap_v(c.v);
  guarded_ = v != c.v;
  c.v = v;
  was_done_before_ = was_done_;
  was_done_ = follower_.done();
  if (!was_done_ || pending_ || last_active_us_ == 0) last_active_us_ = now_;
  last_ = c;
  return c;
}

}  // namespace mbot::control
