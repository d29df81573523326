// In-process exploration run: the simulated robot (evals/sim_robot.hpp) with SLAM, the path
// follower and the exploration state machine, lockstep, from the world's start until COMPLETED
// or FAILED (or the exploration's max_time_s).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "motion_controller/path_follower.hpp"
#include "planning/exploration.hpp"
#include "planning/mission.hpp"
#include "sim/simulator.hpp"
#include "sim/world.hpp"
#include "slam/slam.hpp"

namespace mbot::evals {

struct ExploreRun {
  std::string world;
  uint64_t seed = 0;
  bool success = false;
  double home_err_m = 0, coverage = 0, time_s = 0, distance_m = 0;
  double slam_err_max_m = 0, slam_err_rms_m = 0;  ///< SLAM pose vs truth, sampled every update
  int collisions = 0;
  /// the pose graph's loop closures at the end (--graph), checked against the truth
  int closures = 0, false_closures = 0;
  std::string state, message;   ///< the final state
  std::vector<std::string> log;  ///< each new path and message of the exploration, timed
  std::vector<Pose2> truth;     ///< world frame
  std::vector<Pose2> contacts;  ///< true pose at each new wall contact (world frame)
  OccupancyGrid map;            ///< SLAM map (start frame)
  /// the reachable cells the map does not have free (world frame): what coverage misses
  planning::Unexplored unexplored;
};

/// The JSON row of `eval explore` (what `--json` writes per run).
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ExploreRun, world, seed, success, home_err_m, coverage, time_s,
                                   distance_m, collisions, slam_err_rms_m, slam_err_max_m, closures,
                                   false_closures, state)

/// Everything a run is made of; the defaults come from the profiles eval explore names
/// (slam/explore, controller/explore) and the options structs.
struct ExploreSettings {
  planning::ExplorationOptions exploration;
  control::FollowerOptions ctrl;  ///< final headings are turned off for exploration paths
  slam::SlamOptions slam;         ///< the map is sized to the world by run_exploration
  sim::SimConfig sim;
  planning::MissionOptions mission;
  bool trace = false;  ///< print each decision and wall contact to stderr
};
ExploreRun run_exploration(const sim::World& world, uint64_t seed, const ExploreSettings& settings);
void save_explore_png(const sim::World& world, const ExploreRun& run, const std::string& path);

}  // namespace mbot::evals
