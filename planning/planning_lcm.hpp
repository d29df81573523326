// LCM conversions for the planning processes.
#pragma once

#include <mbot_lcm_msgs/robot_path_t.hpp>
#include <vector>

#include "common/geometry.hpp"

namespace mbot::planning {
mbot_lcm_msgs::robot_path_t path_to_lcm(const std::vector<Pose2>& path, int64_t utime);
}  // namespace mbot::planning
