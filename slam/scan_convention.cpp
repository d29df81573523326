// Lidar angle convention against odometry (see scan_convention.hpp).
#include "slam/scan_convention.hpp"

#include <array>
#include <cmath>

#include "common/trajectory.hpp"

namespace mbot::slam {

namespace {
constexpr int kBins = 360;
constexpr int kMaxShift = 70;  ///< degrees searched either way
using Profile = std::array<float, kBins>;

Profile profile(const LaserScan& s) {
  Profile p{};
  for (size_t i = 0; i < s.ranges.size() && i < s.thetas.size(); ++i) {
    const float r = s.ranges[i];
    if (!std::isfinite(r) || r < 0.05f || r > 20.0f || !std::isfinite(s.thetas[i])) continue;
    double a = std::fmod(static_cast<double>(s.thetas[i]), 2 * M_PI);
    if (a < 0) a += 2 * M_PI;
    const int b = static_cast<int>(a * kBins / (2 * M_PI)) % kBins;
    if (p[b] == 0.0f || r < p[b]) p[b] = r;
  }
  return p;
}

/// The shift (degrees) phi minimising the mean |a(b) - c(b + phi)| over bins both have.
int best_shift(const Profile& a, const Profile& c) {
  int best = 0;
  double best_cost = 1e300;
  for (int phi = -kMaxShift; phi <= kMaxShift; ++phi) {
    double sum = 0;
    int n = 0;
    for (int b = 0; b < kBins; ++b) {
      const float x = a[b], y = c[(b + phi + kBins) % kBins];
      if (x == 0.0f || y == 0.0f) continue;
      sum += std::min(std::abs(x - y), 1.0f);
      ++n;
    }
    if (n < kBins / 6) continue;
    if (sum / n < best_cost) best_cost = sum / n, best = phi;
  }
  return best;
}
}  // namespace

ConventionCheck check_scan_convention(const std::vector<const LaserScan*>& scans,
                                      const std::vector<TimedPose>& odometry, double angle_sign) {
  ConventionCheck c;
  constexpr int64_t kGap = 500'000;
  for (size_t i = 0; i < scans.size(); ++i) {
    Pose2 pi;
    if (!pose_at(odometry, scans[i]->utime, pi, kGap)) continue;
    for (size_t j = i + 1; j < scans.size() && j <= i + 5; ++j) {
      Pose2 pj;
      if (!pose_at(odometry, scans[j]->utime, pj, kGap)) break;
      const double turn = angle_diff(pj.theta, pi.theta);
      if (std::hypot(pj.x - pi.x, pj.y - pi.y) > 0.15) break;
      if (std::abs(turn) < 0.1) continue;
      if (std::abs(turn) > 1.0) break;
      // a point at theta moves to theta - angle_sign * turn, so the profiles align at that shift:
      // phi is the turn the scans saw, in the robot's sense
      const double phi =
          -angle_sign * best_shift(profile(*scans[i]), profile(*scans[j])) * M_PI / 180.0;
      const double tol = 0.35 * std::abs(turn) + 2 * M_PI / 180.0;
      ++c.turns;
      if (std::abs(phi - turn) < tol)
        ++c.agree;
      else if (std::abs(phi + turn) < tol)
        ++c.reversed;
      i = j;  // the next pair starts where this one ended
      break;
    }
  }
  return c;
}

void flip_angles(LaserScan& s) {
  for (auto& t : s.thetas) t = -t;
}

}  // namespace mbot::slam
