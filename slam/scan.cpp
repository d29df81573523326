// Scan checking and moving-scan correction.
#include "slam/scan.hpp"

#include <cmath>

namespace mbot::slam {

LaserScan sanitize(const LaserScan& in, float min_range, ScanStats* stats) {
  LaserScan out;
  out.utime = in.utime;
  ScanStats s;
  const size_t n = std::min(in.ranges.size(), in.thetas.size());
  const bool timed = in.times.size() >= n && n > 0;
  for (size_t i = 0; i < n; ++i) {
    ++s.beams;
    const float r = in.ranges[i], t = in.thetas[i];
    if (!std::isfinite(r) || !std::isfinite(t)) {
      ++s.nonfinite;
      continue;
    }
    if (r <= 0.0f) {
      ++s.nonpositive;
      continue;
    }
    if (r < min_range) {
      ++s.too_short;
      continue;
    }
    out.ranges.push_back(r);
    out.thetas.push_back(t);
    if (timed) out.times.push_back(in.times[i]);
  }
  if (stats) stats->add(s);
  return out;
}

std::vector<BeamPoint> beams_in_reference_frame(const LaserScan& scan, const TimedPose& p0,
                                                const TimedPose& p1, int64_t ref_utime,
                                                double max_range, double angle_sign) {
  std::vector<BeamPoint> out;
  out.reserve(scan.ranges.size());
  const Pose2 ref = interpolate(p0.pose, p0.utime, p1.pose, p1.utime, ref_utime);
  const Pose2 ref_inv = inverse(ref);
  const bool timed = scan.times.size() == scan.ranges.size();
  Pose2 last_rel;
  int64_t last_t = -1;
  for (size_t i = 0; i < scan.ranges.size(); ++i) {
    const int64_t t = timed ? scan.times[i] : scan.utime;
    if (t != last_t) {
      const Pose2 at = interpolate(p0.pose, p0.utime, p1.pose, p1.utime, t);
      last_rel = compose(ref_inv, at);
      last_t = t;
    }
    const bool hit = scan.ranges[i] < max_range;
    const double r = hit ? scan.ranges[i] : max_range;
    const double a = last_rel.theta + angle_sign * scan.thetas[i];
    out.push_back({static_cast<float>(last_rel.x), static_cast<float>(last_rel.y),
                   static_cast<float>(last_rel.x + r * std::cos(a)),
                   static_cast<float>(last_rel.y + r * std::sin(a)), hit});
  }
  return out;
}

}  // namespace mbot::slam
