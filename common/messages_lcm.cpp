// Shared message conversions (see messages_lcm.hpp).
#include "common/messages_lcm.hpp"

#include <fmt/format.h>

#include <cmath>

namespace mbot {

namespace {
template <class M>
TimedPose pose_from(const M& m, const char* what) {
  if (!std::isfinite(m.x) || !std::isfinite(m.y) || !std::isfinite(m.theta))
    throw MessageError(fmt::format("non-finite {} ({}, {}, {})", what, m.x, m.y, m.theta));
  if (!utime_ok(m.utime))
    throw MessageError(fmt::format("{} utime {} out of range", what, m.utime));
  return {m.utime, {m.x, m.y, m.theta}};
}
}  // namespace

TimedPose from_lcm(const mbot_lcm_msgs::pose_xyt_t& m) { return pose_from(m, "pose"); }
TimedPose from_lcm(const mbot_lcm_msgs::odometry_t& m) { return pose_from(m, "odometry"); }

LaserScan from_lcm(const mbot_lcm_msgs::lidar_t& m) {
  const size_t n = static_cast<size_t>(std::max(0, m.num_ranges));
  if (m.num_ranges < 0 || m.ranges.size() != n || m.thetas.size() != n)
    throw MessageError(fmt::format("malformed scan ({} ranges, {} angles for num_ranges {})",
                                   m.ranges.size(), m.thetas.size(), m.num_ranges));
  if (!utime_ok(m.utime)) throw MessageError(fmt::format("scan utime {} out of range", m.utime));
  LaserScan s;
  s.utime = m.utime;
  s.ranges = m.ranges;
  s.thetas = m.thetas;
  if (m.times.size() == n) {
    s.times = m.times;
    for (size_t i = 0; i < n; ++i)
      if (!utime_ok(s.times[i]) || (i > 0 && s.times[i] < s.times[i - 1])) {
        s.times.clear();
        break;
      }
  }
  if (m.intensities.size() == n) s.intensities = m.intensities;
  return s;
}

mbot_lcm_msgs::lidar_t to_lcm(const LaserScan& s) {
  mbot_lcm_msgs::lidar_t l{};
  l.utime = s.utime;
  l.num_ranges = static_cast<int32_t>(s.ranges.size());
  l.ranges = s.ranges;
  l.thetas = s.thetas;
  l.times = s.times;
  l.intensities = s.intensities;
  const size_t n = s.ranges.size();
  l.thetas.resize(n);
  l.times.resize(n, s.utime);
  l.intensities.resize(n, 0.0f);
  return l;
}

std::vector<Pose2> from_lcm(const mbot_lcm_msgs::robot_path_t& m) {
  if (m.path_length < 0 || m.path.size() != static_cast<size_t>(m.path_length))
    throw MessageError(
        fmt::format("path of {} waypoints for path_length {}", m.path.size(), m.path_length));
  std::vector<Pose2> path;
  for (const auto& p : m.path) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.theta))
      throw MessageError("path with a non-finite waypoint");
    path.push_back({p.x, p.y, p.theta});
  }
  return path;
}

mbot_lcm_msgs::robot_path_t to_lcm(const std::vector<Pose2>& path, int64_t utime) {
  mbot_lcm_msgs::robot_path_t m{};
  m.utime = utime;
  for (const auto& p : path) m.path.push_back(to_lcm<mbot_lcm_msgs::pose_xyt_t>({utime, p}));
  m.path_length = static_cast<int32_t>(m.path.size());
  return m;
}

}  // namespace mbot
