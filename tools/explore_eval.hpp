// In-process exploration run: simulator + firmware + path follower + SLAM + exploration state
// machine, lockstep, from the world's start until COMPLETED or FAILED.
#pragma once

#include <string>
#include <vector>

#include "planning/exploration.hpp"
#include "sim/world.hpp"
#include "slam/slam.hpp"

namespace mbot::tools {

struct ExploreRun {
  uint64_t seed = 0;
  bool success = false;
  double home_err_m = 0, coverage = 0, time_s = 0, distance_m = 0;
  double slam_err_max_m = 0, slam_err_rms_m = 0;  ///< SLAM pose vs truth, sampled every 0.5 s
  int collisions = 0;
  std::string final_state, message;
  std::vector<Pose2> truth;     ///< world frame
  std::vector<Pose2> contacts;  ///< true pose at each new wall contact (world frame)
  OccupancyGrid map;            ///< SLAM map (start frame)
};

/// Share of the true world's free space reachable from its start (robot radius 0.12 m) that the
/// SLAM map (start frame) knows as free.
double explore_coverage(const sim::World& world, const OccupancyGrid& slam_map);

/// default_sim_slam_options() with freeze_after_scans = 8 and home_relocalize_radius = 1.5 m (what
/// exploration measured best: docs/planning.md).
slam::SlamOptions default_explore_slam_options();

struct ExploreSettings {
  double timeout_s = 1500.0;
  planning::ExplorationOptions exploration;
  double pos_tolerance = 0.02;  ///< path follower: waypoint reached (m)
  /// Path follower caps (m/s, rad/s). Turning in place at 1 rad/s rather than pi/2 halves the
  /// rotation within a scan; measured: fewer SLAM failures in the maze.
  double max_v = 0.3, max_w = 1.0;
  /// SLAM: default_explore_slam_options(); the map is sized to the world by run_exploration.
  slam::SlamOptions slam = default_explore_slam_options();
};
ExploreRun run_exploration(const sim::World& world, uint64_t seed,
                           const ExploreSettings& settings = {});
void save_explore_png(const sim::World& world, const ExploreRun& run, const std::string& path);

}  // namespace mbot::tools
