// Odometry that starts again from zero (restarted firmware, a reset board, RESET_ODOMETRY) made
// continuous for its consumers: the new origin is put at the last pose, so a consumer's odometry
// frame (SLAM's, the controller's map-from-odometry correction) stays one frame. The motion
// across the reset is lost (the robot had stopped: its watchdog; SLAM's scan match corrects it).
#pragma once

#include <cstdint>

#include "common/geometry.hpp"

namespace mbot {

struct OdometryContinuityOptions {
  double silence_s = 0.5;  ///< after a silence this long, a pose at the origin is a restart
  double origin_m = 0.01;  ///< "at the origin": within this (and 0.01 rad)
  double jump_m = 0.3;     ///< a step longer than this + max_speed * dt is a restart
  double max_speed = 1.5;  ///< m/s (dt at most 1 s)
  double jump_rad = 0.5;   ///< a turn larger than this + max_turn * dt is a restart
  double max_turn = 8.0;   ///< rad/s
};

class OdometryContinuity {
 public:
  explicit OdometryContinuity(OdometryContinuityOptions o = {}) : o_(o) {}
  /// The continuous pose for a raw odometry pose at utime (out of order: mapped, not checked).
  Pose2 on_odometry(int64_t utime, const Pose2& raw);
  int restarts() const { return restarts_; }
  /// A continuous pose back in the raw frame of now (what a restarted consumer will receive).
  Pose2 to_raw(const Pose2& continuous) const { return compose(inverse(offset_), continuous); }

 private:
  OdometryContinuityOptions o_;
  bool have_ = false;
  int64_t last_t_ = 0;
  Pose2 last_raw_, offset_;  // continuous = offset (+) raw
  int restarts_ = 0;
};

}  // namespace mbot
