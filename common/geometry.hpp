// Small 2D geometry: poses, angle wrapping, interpolation and composition.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

namespace mbot {

constexpr double kPi = std::numbers::pi;

/// Wraps an angle to (-pi, pi].
inline double wrap_angle(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

/// Smallest signed difference a - b, in (-pi, pi].
inline double angle_diff(double a, double b) { return wrap_angle(a - b); }

struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

/// A pose at a time (us): odometry, ground truth, an estimate.
struct TimedPose {
  int64_t utime = 0;
  Pose2 pose;
};

/// Pose at time t between two timed poses (linear in x, y; shortest arc in theta). t outside the
/// interval extrapolates linearly.
inline Pose2 interpolate(const Pose2& a, int64_t ta, const Pose2& b, int64_t tb, int64_t t) {
  if (tb == ta) return b;
  const double s = static_cast<double>(t - ta) / static_cast<double>(tb - ta);
  return {a.x + s * (b.x - a.x), a.y + s * (b.y - a.y),
          wrap_angle(a.theta + s * angle_diff(b.theta, a.theta))};
}

/// a (+) b: b expressed in a's frame, mapped to the world.
inline Pose2 compose(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, wrap_angle(a.theta + b.theta)};
}

inline Pose2 inverse(const Pose2& p) {
  const double c = std::cos(p.theta), s = std::sin(p.theta);
  return {-c * p.x - s * p.y, s * p.x - c * p.y, wrap_angle(-p.theta)};
}

/// b relative to a: inverse(a) (+) b.
inline Pose2 relative(const Pose2& a, const Pose2& b) { return compose(inverse(a), b); }

inline double distance(const Pose2& a, const Pose2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

}  // namespace mbot
