// LCM <-> SLAM conversions.
#include "slam/slam_lcm.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace mbot::slam {

mbot_lcm_msgs::particles_t to_lcm(const std::vector<Particle>& p, int64_t utime,
                                  size_t max_particles) {
  mbot_lcm_msgs::particles_t m{};
  m.utime = utime;
  const size_t stride = std::max<size_t>(1, p.size() / max_particles);
  for (size_t i = 0; i < p.size(); i += stride) {
    mbot_lcm_msgs::particle_t q{};
    q.pose = mbot::to_lcm<mbot_lcm_msgs::pose_xyt_t>({utime, p[i].pose});
    q.parent_pose = mbot::to_lcm<mbot_lcm_msgs::pose_xyt_t>({utime, p[i].parent});
    q.weight = p[i].weight;
    m.particles.push_back(q);
  }
  m.num_particles = static_cast<int32_t>(m.particles.size());
  return m;
}

namespace {

Mode mode_from(int8_t mode, const char* channel) {
  using M = mbot_lcm_msgs::slam_mode_t;
  switch (mode) {
    case M::MAPPING:
      return Mode::kMapping;
    case M::LOCALIZATION:
      return Mode::kLocalization;
    case M::FULL:
      return Mode::kFull;
  }
  throw MessageError(std::string(channel) + ": unknown mode " + std::to_string(mode));
}

int8_t mode_to(Mode m) {
  using M = mbot_lcm_msgs::slam_mode_t;
  switch (m) {
    case Mode::kMapping:
      return M::MAPPING;
    case Mode::kLocalization:
      return M::LOCALIZATION;
    case Mode::kFull:
      break;
  }
  return M::FULL;
}

}  // namespace

std::string describe(const ModeRequest& r) {
  return fmt::format(
      "{} mode{}{}", mode_name(r.mode), r.map_file.empty() ? "" : " in " + r.map_file,
      r.start == SlamNode::Start::kGlobal ? ", global start"
      : r.start == SlamNode::Start::kAtPose
          ? fmt::format(", start at ({:.2f}, {:.2f}, {:.2f})", r.pose.x, r.pose.y, r.pose.theta)
          : "");
}

ModeRequest from_lcm(const mbot_lcm_msgs::slam_mode_t& m) {
  using M = mbot_lcm_msgs::slam_mode_t;
  ModeRequest r;
  r.mode = mode_from(m.mode, "SLAM_MODE");
  r.map_file = m.map_file;
  switch (m.start) {
    case M::START_KEEP:
      break;
    case M::START_AT_POSE:
      r.start = SlamNode::Start::kAtPose;
      r.pose = mbot::from_lcm(m.pose).pose;  // MessageError on a non-finite pose
      break;
    case M::START_GLOBAL:
      r.start = SlamNode::Start::kGlobal;
      break;
    default:
      throw MessageError("SLAM_MODE: unknown start " + std::to_string(m.start));
  }
  return r;
}

mbot_lcm_msgs::slam_mode_t to_lcm(const ModeRequest& r, int64_t utime) {
  using M = mbot_lcm_msgs::slam_mode_t;
  mbot_lcm_msgs::slam_mode_t m{};
  m.utime = utime;
  m.mode = mode_to(r.mode);
  m.map_file = r.map_file;
  m.start = r.start == SlamNode::Start::kAtPose   ? M::START_AT_POSE
            : r.start == SlamNode::Start::kGlobal ? M::START_GLOBAL
                                                  : M::START_KEEP;
  m.pose = mbot::to_lcm<mbot_lcm_msgs::pose_xyt_t>({utime, r.pose});
  return m;
}

SlamStatus from_lcm(const mbot_lcm_msgs::slam_status_t& m) {
  if (!std::isfinite(m.spread_m) || !std::isfinite(m.fit) || m.spread_m < 0 || m.scans < 0)
    throw MessageError("SLAM_STATUS: non-finite or negative spread, fit or scan count");
  return {m.utime, mode_from(m.mode, "SLAM_STATUS"), m.global_start != 0, m.scans, m.spread_m,
          m.fit};
}

mbot_lcm_msgs::slam_status_t to_lcm(const SlamStatus& s) {
  mbot_lcm_msgs::slam_status_t m{};
  m.utime = s.utime;
  m.mode = mode_to(s.mode);
  m.global_start = s.global;
  m.scans = static_cast<int32_t>(s.scans);
  m.spread_m = static_cast<float>(s.spread_m);
  m.fit = static_cast<float>(s.fit);
  return m;
}

}  // namespace mbot::slam
