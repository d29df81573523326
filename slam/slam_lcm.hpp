// Conversions between LCM messages and SLAM library types (the one place for them).
#pragma once

#include <CLI/CLI.hpp>
#include <mbot_lcm_msgs/lidar_t.hpp>
#include <mbot_lcm_msgs/occupancy_grid_t.hpp>
#include <mbot_lcm_msgs/particles_t.hpp>

#include "common/occupancy_grid.hpp"
#include "common/occupancy_grid_lcm.hpp"
#include "slam/particle_filter.hpp"
#include "slam/scan.hpp"
#include "slam/slam.hpp"

namespace mbot::slam {
LaserScan from_lcm(const mbot_lcm_msgs::lidar_t& m);
mbot_lcm_msgs::particles_t to_lcm(const std::vector<Particle>& p, int64_t utime,
                                  size_t max_particles = 500);
/// The model options the slam process, slam_replay, `mbot_eval slam` and `mbot_eval explore`
/// share (--resolution, --hit, --miss, --max-range, --k1, --k2, --sigma, --freeze-after-scans,
/// --home-relocalize, --map-max-turn, --proposal-inflation, the scan matcher's --prior-*). The
/// seed is each caller's own (the evaluations run several).
void add_slam_model_options(CLI::App& app, SlamOptions& o);
}  // namespace mbot::slam
