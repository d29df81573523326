// The lidar guard (see scan_guard.hpp).
#include "motion_controller/scan_guard.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace mbot::control {

void GuardOptions::validate() const {
  auto check = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("controller option ") + what);
  };
  check(radius > 0 && std::isfinite(radius), "guard_radius must be > 0");
  check(margin >= 0 && std::isfinite(margin), "guard_margin must be >= 0");
  check(decel > 0 && std::isfinite(decel), "guard_decel must be > 0");
  check(latency_s >= 0 && std::isfinite(latency_s), "guard_latency_s must be >= 0");
  check(min_range >= 0 && std::isfinite(min_range), "lidar_min_range must be >= 0");
  check(std::isfinite(lidar_x), "lidar_x must be finite");
  check(angle_sign == 1.0 || angle_sign == -1.0, "scan_angle_sign must be 1 or -1");
}

ScanGuard::ScanGuard(const GuardOptions& o) : o_(o) { o_.validate(); }

void ScanGuard::on_odometry(int64_t utime, const Pose2& odom) {
  if (!odom_.empty() && utime < odom_.back().utime) {  // a clock that went back: a new frame
    odom_.clear();
    points_.clear();
  }
  odom_.push_back({utime, odom});
  while (odom_.size() > 2 && odom_.back().utime - odom_.front().utime > 1'000'000)
    odom_.pop_front();
}

Pose2 ScanGuard::odometry_at(int64_t utime) const {
  if (utime <= odom_.front().utime) return odom_.front().pose;
  if (utime >= odom_.back().utime) return odom_.back().pose;
  const auto b = std::lower_bound(odom_.begin(), odom_.end(), utime,
                                  [](const TimedPose& p, int64_t t) { return p.utime < t; });
  const auto a = b - 1;
  return interpolate(a->pose, a->utime, b->pose, b->utime, utime);
}

void ScanGuard::on_scan(const LaserScan& scan) {
  if (odom_.empty()) return;
  const Pose2& now = odom_.back().pose;
  const double lx = now.x + o_.lidar_x * std::cos(now.theta);
  const double ly = now.y + o_.lidar_x * std::sin(now.theta);
  const size_t n = std::min(scan.ranges.size(), scan.thetas.size());
  const bool timed = scan.times.size() == n;
  auto usable = [&](size_t i) {  // a finite echo at or beyond the minimum range
    const float r = scan.ranges[i];
    return std::isfinite(r) && std::isfinite(scan.thetas[i]) && r >= o_.min_range && r > 0;
  };
  // What the lidar cannot see any more (inside its minimum range) is remembered, unless a beam of
  // this scan went well past it (within a degree): a wall just inside the blind zone returns now
  // and then an echo from beyond it (range noise), which must not clear it; the rest of the last
  // scan is replaced by this one.
  constexpr double kCleared = 0.15;  // m beyond the point
  constexpr int kBins = 360;
  std::vector<float> farthest(kBins, 0.0f);
  auto bin = [](double angle) {
    const double a = wrap_angle(angle) + kPi;  // [0, 2 pi]
    return std::min(kBins - 1, static_cast<int>(a / (2 * kPi) * kBins));
  };
  for (size_t i = 0; i < n; ++i)
    if (usable(i)) {
      float& f = farthest[static_cast<size_t>(bin(o_.angle_sign * scan.thetas[i]))];
      f = std::max(f, scan.ranges[i]);
    }
  std::vector<Point> next;
  for (const auto& p : points_) {
    const double d = std::hypot(p.x - lx, p.y - ly);
    if (d >= o_.min_range || next.size() >= kMaxRemembered) continue;
    const int b = bin(std::atan2(p.y - ly, p.x - lx) - now.theta);
    const auto past = [&](int k) { return farthest[static_cast<size_t>((k + kBins) % kBins)]; };
    if (std::max({past(b - 1), past(b), past(b + 1)}) > d + kCleared) continue;  // a beam went by
    next.push_back(p);
  }
  constexpr double kNear = 1.0;  // m: nothing farther can matter at the speeds of this robot
  for (size_t i = 0; i < n; ++i) {
    const double r = scan.ranges[i], a = scan.thetas[i];
    if (!usable(i) || r > kNear) continue;
    const Pose2 at = odometry_at(timed ? scan.times[i] : scan.utime);
    const double heading = at.theta + o_.angle_sign * a;
    next.push_back({at.x + o_.lidar_x * std::cos(at.theta) + r * std::cos(heading),
                    at.y + o_.lidar_x * std::sin(at.theta) + r * std::sin(heading)});
  }
  points_ = std::move(next);
}

double ScanGuard::free_distance(bool forward) const {
  double best = std::numeric_limits<double>::infinity();
  if (odom_.empty()) return best;
  const Pose2& at = odom_.back().pose;
  const double c = std::cos(at.theta), s = std::sin(at.theta), r2 = o_.radius * o_.radius;
  for (const auto& p : points_) {
    const double dx = p.x - at.x, dy = p.y - at.y;
    const double x = (forward ? 1.0 : -1.0) * (c * dx + s * dy), y = -s * dx + c * dy;
    if (x < 0 || y * y >= r2) continue;  // behind, or outside the band the body sweeps
    best = std::min(best, x - std::sqrt(r2 - y * y));
  }
  return best;
}

double ScanGuard::speed_cap(double free) const {
  const double room = free - o_.margin;
  if (!(room > 0)) return 0.0;
  if (std::isinf(room)) return room;
  // v * latency + v^2 / (2 decel) = room
  const double l = o_.latency_s;
  return o_.decel * (std::sqrt(l * l + 2.0 * room / o_.decel) - l);
}

double ScanGuard::cap_v(double v) const {
  if (!o_.enabled || v == 0.0) return v;
  if (v > 0) return std::min(v, speed_cap(free_distance(true)));
  return std::max(v, -speed_cap(free_distance(false)));
}

}  // namespace mbot::control
