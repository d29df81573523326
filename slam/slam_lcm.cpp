// LCM <-> SLAM conversions.
#include "slam/slam_lcm.hpp"

#include <algorithm>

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

Mode from_lcm(const mbot_lcm_msgs::slam_mode_t& m) {
  using M = mbot_lcm_msgs::slam_mode_t;
  switch (m.mode) {
    case M::MAPPING:
      return Mode::kMapping;
    case M::LOCALIZATION:
      return Mode::kLocalization;
    case M::FULL:
      return Mode::kFull;
  }
  throw MessageError("SLAM_MODE: unknown mode " + std::to_string(m.mode));
}

}  // namespace mbot::slam
