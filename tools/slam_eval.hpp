// In-process SLAM evaluation in simulation: simulator + firmware + RTR controller + SLAM, stepped
// in lockstep, driving a world's fixed route with the controller on the SLAM pose. SLAM starts at
// (0, 0, 0) in its own frame (the start frame) and gets no ground truth.
#pragma once

#include <string>
#include <vector>

#include "sim/world.hpp"
#include "slam/slam.hpp"

namespace mbot::tools {

struct SlamRun {
  uint64_t seed = 0;
  double pos_rms_m = 0, pos_max_m = 0, heading_rms_deg = 0, heading_max_deg = 0;
  double particle_spread_mean_m = 0, map_wall_agreement = 0;
  int collisions = 0, scans = 0;
  bool completed = false;
  double duration_s = 0;
  std::vector<Pose2> truth, estimate;  ///< per scan, start frame
  std::vector<double> times_s;         ///< per scan, sim time
  OccupancyGrid map;
};

slam::SlamOptions default_sim_slam_options();
SlamRun run_slam_route(const sim::World& world, uint64_t seed, const slam::SlamOptions& opts,
                       double max_v = 0.3, double timeout_s = 900.0);
/// The SLAM map (built in the start frame) resampled onto the world map's grid: +100 occupied,
/// -100 free, 0 unknown. For pictures over the true world.
OccupancyGrid slam_map_in_world(const sim::World& world, const OccupancyGrid& start_frame_map);
/// CSV, one line per scan: scan, time_s, truth x y theta, estimate x y theta, position error (m),
/// heading error (deg). Creates the directory.
void save_slam_trace(const SlamRun& run, const std::string& path);
/// PNG: SLAM map (in the world frame), both trajectories.
void save_slam_overlay(const sim::World& world, const SlamRun& run, const std::string& path);

}  // namespace mbot::tools
