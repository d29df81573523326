#include "common/odometry_continuity.hpp"

#include <algorithm>
#include <cmath>

namespace mbot {

Pose2 OdometryContinuity::on_odometry(int64_t utime, const Pose2& raw) {
  if (have_ && utime <= last_t_) return compose(offset_, raw);
  if (have_) {
    const double dt = (utime - last_t_) * 1e-6, dt_cap = std::min(dt, 1.0);
    const bool at_origin = std::hypot(raw.x, raw.y) < o_.origin_m && std::abs(raw.theta) < 0.01;
    const bool was_away = std::hypot(last_raw_.x, last_raw_.y) > 5 * o_.origin_m;
    const bool restarted_at_origin = dt >= o_.silence_s && at_origin && was_away;
    const bool jumped =
        distance(raw, last_raw_) > o_.jump_m + o_.max_speed * dt_cap ||
        std::abs(angle_diff(raw.theta, last_raw_.theta)) > o_.jump_rad + o_.max_turn * dt_cap;
    if (restarted_at_origin || jumped) {
      offset_ = compose(compose(offset_, last_raw_), inverse(raw));  // raw now = the last pose
      ++restarts_;
    }
  }
  have_ = true;
  last_t_ = utime;
  last_raw_ = raw;
  return compose(offset_, raw);
}

}  // namespace mbot
