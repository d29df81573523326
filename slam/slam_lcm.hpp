// Conversions between LCM messages and SLAM library types (the one place for them; the shared
// pose and scan conversions are in common/messages_lcm.hpp).
#pragma once

#include <mbot_lcm_msgs/particles_t.hpp>
#include <mbot_lcm_msgs/slam_mode_t.hpp>

#include "common/messages_lcm.hpp"
#include "common/occupancy_grid_lcm.hpp"
#include "slam/particle_filter.hpp"
#include "slam/slam.hpp"

namespace mbot::slam {
mbot_lcm_msgs::particles_t to_lcm(const std::vector<Particle>& p, int64_t utime,
                                  size_t max_particles = 500);
/// SLAM_MODE's mode by the type's named constants; MessageError for any other value.
Mode from_lcm(const mbot_lcm_msgs::slam_mode_t& m);
}  // namespace mbot::slam
