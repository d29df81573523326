// In-process SLAM evaluation in simulation: simulator + firmware + RTR controller + SLAM, stepped
// in lockstep, driving a world's fixed route with the controller on the SLAM pose. SLAM starts at
// (0, 0, 0) in its own frame (the start frame) and gets no ground truth.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "motion_controller/path_follower.hpp"
#include "sim/simulator.hpp"
#include "sim/world.hpp"
#include "slam/slam.hpp"

namespace mbot::evals {

struct SlamRun {
  std::string world;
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

/// The JSON row of `eval slam` (what `--json` writes per run).
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(SlamRun, world, seed, pos_rms_m, pos_max_m, heading_rms_deg,
                                   heading_max_deg, particle_spread_mean_m, map_wall_agreement,
                                   collisions, completed, scans)

/// Drives the world's route with the controller (ctrl, final headings off) on the SLAM pose.
SlamRun run_slam_route(const sim::World& world, uint64_t seed, const sim::SimConfig& sim,
                       const slam::SlamOptions& opts, const control::FollowerOptions& ctrl,
                       double timeout_s = 900.0);
/// CSV, one line per scan: scan, time_s, truth x y theta, estimate x y theta, position error (m),
/// heading error (deg). Creates the directory.
void save_slam_trace(const SlamRun& run, const std::string& path);
/// PNG: SLAM map (in the world frame), both trajectories.
void save_slam_overlay(const sim::World& world, const SlamRun& run, const std::string& path);

}  // namespace mbot::evals
