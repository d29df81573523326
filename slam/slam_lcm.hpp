// Conversions between LCM messages and SLAM library types (the one place for them; the shared
// pose and scan conversions are in common/messages_lcm.hpp).
#pragma once

#include <mbot_lcm_msgs/particles_t.hpp>
#include <mbot_lcm_msgs/slam_mode_t.hpp>
#include <mbot_lcm_msgs/slam_status_t.hpp>
#include <string>

#include "common/messages_lcm.hpp"
#include "common/occupancy_grid_lcm.hpp"
#include "slam/particle_filter.hpp"
#include "slam/slam.hpp"
#include "slam/slam_node.hpp"

namespace mbot::slam {
mbot_lcm_msgs::particles_t to_lcm(const std::vector<Particle>& p, int64_t utime,
                                  size_t max_particles = 500);
/// What SLAM_MODE asks for.
struct ModeRequest {
  Mode mode = Mode::kFull;
  std::string map_file;  ///< "" keeps the current map
  SlamNode::Start start = SlamNode::Start::kKeep;
  Pose2 pose;  ///< kAtPose
};
/// SLAM_MODE by the type's named constants; MessageError for any other value or a non-finite pose.
ModeRequest from_lcm(const mbot_lcm_msgs::slam_mode_t& m);
mbot_lcm_msgs::slam_mode_t to_lcm(const ModeRequest& r, int64_t utime);
/// "localization mode in FILE, start at (x, y, theta)": what a switch did, for the log.
std::string describe(const ModeRequest& r);
SlamStatus from_lcm(const mbot_lcm_msgs::slam_status_t& m);
mbot_lcm_msgs::slam_status_t to_lcm(const SlamStatus& s);
}  // namespace mbot::slam
