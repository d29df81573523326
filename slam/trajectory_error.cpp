// Absolute trajectory error (see trajectory_error.hpp).
#include "slam/trajectory_error.hpp"

#include <algorithm>
#include <cmath>

#include "common/trajectory.hpp"

namespace mbot::slam {

namespace {
void stats(const std::vector<double>& v, double& rms, double& mx, double& mn, double& sd) {
  if (v.empty()) return;
  double sum = 0, s2 = 0;
  mx = 0, mn = 1e300;
  for (double x : v) sum += x, s2 += x * x, mx = std::max(mx, x), mn = std::min(mn, x);
  rms = std::sqrt(s2 / v.size());
  const double mean = sum / v.size();
  sd = std::sqrt(std::max(0.0, s2 / v.size() - mean * mean));
}
}  // namespace

TrajectoryError trajectory_error(const std::vector<TimedPose>& est,
                                 const std::vector<TimedPose>& truth, int64_t offset) {
  TrajectoryError e;
  std::vector<std::pair<Pose2, Pose2>> pairs;
  for (const auto& s : est) {
    Pose2 tp;
    if (pose_at(truth, s.utime + offset, tp, 300'000)) pairs.push_back({s.pose, tp});
  }
  if (pairs.size() < 2) return e;
  double mex = 0, mey = 0, mtx = 0, mty = 0;
  for (const auto& [a, b] : pairs) mex += a.x, mey += a.y, mtx += b.x, mty += b.y;
  const double n = static_cast<double>(pairs.size());
  mex /= n, mey /= n, mtx /= n, mty /= n;
  double sxx = 0, sxy = 0, spread2 = 0;
  for (const auto& [a, b] : pairs) {
    const double ax = a.x - mex, ay = a.y - mey, bx = b.x - mtx, by = b.y - mty;
    sxx += ax * bx + ay * by;
    sxy += ax * by - ay * bx;
    spread2 += bx * bx + by * by;
  }
  double rot = std::atan2(sxy, sxx);
  if (spread2 / n < 0.1 * 0.1) {
    double cs = 0, sn = 0;
    for (const auto& [a, b] : pairs)
      cs += std::cos(b.theta - a.theta), sn += std::sin(b.theta - a.theta);
    rot = std::atan2(sn, cs);
    e.rotation_from_headings = true;
  }
  const double c = std::cos(rot), s = std::sin(rot);
  std::vector<double> pe, he;
  for (const auto& [a, b] : pairs) {
    const double x = mtx + c * (a.x - mex) - s * (a.y - mey),
                 y = mty + s * (a.x - mex) + c * (a.y - mey);
    pe.push_back(std::hypot(x - b.x, y - b.y));
    he.push_back(std::abs(angle_diff(a.theta + rot, b.theta)) * 180 / kPi);
  }
  e.n = static_cast<int>(pe.size());
  stats(pe, e.pos_rms_m, e.pos_max_m, e.pos_min_m, e.pos_std_m);
  stats(he, e.heading_rms_deg, e.heading_max_deg, e.heading_min_deg, e.heading_std_deg);
  return e;
}

ClosureTruth check_closures(const PoseGraph& graph, const std::vector<int64_t>& node_times,
                            const std::vector<TimedPose>& truth, int64_t offset, double max_xy,
                            double max_theta) {
  ClosureTruth c;
  double sum = 0;
  for (const auto& e : graph.edges()) {
    if (!e.robust || size_t(e.from) >= node_times.size() || size_t(e.to) >= node_times.size())
      continue;
    Pose2 a, b;
    if (!pose_at(truth, node_times[size_t(e.from)] + offset, a, 300'000) ||
        !pose_at(truth, node_times[size_t(e.to)] + offset, b, 300'000))
      continue;
    const Pose2 t = relative(a, b);
    const double dxy = std::hypot(t.x - e.relative.x, t.y - e.relative.y);
    const double dth = std::abs(angle_diff(t.theta, e.relative.theta));
    ++c.closures;
    sum += dxy;
    c.max_err_m = std::max(c.max_err_m, dxy), c.max_err_rad = std::max(c.max_err_rad, dth);
    if (dxy > max_xy || dth > max_theta) {
      ++c.false_closures;
      c.false_at.push_back(node_times[size_t(e.to)]);
    }
  }
  if (c.closures) c.mean_err_m = sum / c.closures;
  return c;
}

}  // namespace mbot::slam
