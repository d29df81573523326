// LCM conversions for the planning processes.
#include "planning/planning_lcm.hpp"

namespace mbot::planning {

mbot_lcm_msgs::robot_path_t path_to_lcm(const std::vector<Pose2>& path, int64_t utime) {
  mbot_lcm_msgs::robot_path_t m{};
  m.utime = utime;
  for (const auto& p : path) {
    mbot_lcm_msgs::pose_xyt_t q{};
    q.utime = utime;
    q.x = static_cast<float>(p.x), q.y = static_cast<float>(p.y);
    q.theta = static_cast<float>(p.theta);
    m.path.push_back(q);
  }
  m.path_length = static_cast<int32_t>(m.path.size());
  return m;
}

}  // namespace mbot::planning
