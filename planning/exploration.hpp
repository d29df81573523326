// Frontier exploration state machine (the course's exploration_status_t states):
// INITIALIZING -> EXPLORING_MAP -> RETURNING_HOME -> COMPLETED_EXPLORATION, or FAILED_EXPLORATION.
// Exploring picks the reachable frontier with the lowest travel cost minus a size bonus, plans to
// it with A* (proximity cost, robot radius), replans when the map blocks the path, blacklists
// frontiers it cannot reach or makes no progress toward, and returns home when no reachable
// frontier is left; it completes within home_tolerance of the start.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/geometry.hpp"
#include "common/occupancy_grid.hpp"
#include "planning/astar.hpp"
#include "planning/frontiers.hpp"

namespace mbot::planning {

enum class ExploreState : int8_t {
  kInitializing = 0,
  kExploring = 1,
  kReturningHome = 2,
  kCompleted = 6,
  kFailed = 7
};
const char* state_name(ExploreState s);

struct ExplorationOptions {
  /// m to the walls' faces (the distance grid is physical since issue 12): the body's 0.10 m and
  /// a margin; the 0.12 m of before, measured to cell centres on the 2.5 cm SLAM map, kept
  /// 0.1125 m from a wall's face, as 0.11 does now
  double robot_radius = 0.11;
  double proximity_weight = 5.0, band = 0.35, exponent = 2.0;
  int min_frontier_cells = 6;
  double size_weight = 0.02;  ///< m of travel a frontier cell is worth
  double home_tolerance =
      0.03;  ///< on the SLAM pose: leaves room for its error within the 0.05 m target
  double reach_tolerance = 0.15;    ///< frontier goal reached
  double clearance_margin = 0.05;   ///< m beyond the robot radius that path simplification keeps
  double view_margin = 0.1;         ///< m beyond the robot radius a frontier goal must stay clear
  double progress_step = 0.1;       ///< m the rest of the path must shrink to count as progress
  double same_target_radius = 0.3;  ///< m: a frontier goal this close to the target is the same
  double init_time_s = 1.0;
  double replan_period_s = 2.0;
  double progress_timeout_s = 20.0;  ///< the rest of the path not 0.1 m shorter: blacklist it
  /// Standing this long without progress on a path: the path is sent again, planned from where
  /// the robot is (a controller restarted without it, or a lost CONTROLLER_PATH), once per stand.
  double resend_after_s = 5.0;
  double blacklist_radius = 0.4;
  /// Before returning home, frontiers blacklisted for lack of progress get one more try (the map,
  /// and so the path, may have changed since the timeout).
  bool retry_no_progress = true;
  double max_time_s = 1500.0;    ///< s of exploration before FAILED (the missions' limit too)
  double update_period_s = 0.5;  ///< s of bus (sim) time between updates
};

struct ExplorationOutput {
  ExploreState state = ExploreState::kInitializing;
  bool new_path = false;
  std::vector<Pose2> path;
  std::string message;
  int frontiers = 0;
  std::vector<std::pair<double, double>> frontier_goals;  ///< reachable frontiers (when replanned)
  bool have_target = false;
  double target_x = 0, target_y = 0;  ///< the frontier goal being explored, or home
};

class Exploration {
 public:
  explicit Exploration(const ExplorationOptions& o = {}) : o_(o) {}
  ExplorationOutput update(const OccupancyGrid& map, const Pose2& pose, double t);
  ExploreState state() const { return state_; }
  const Pose2& home() const { return home_; }
  const ExplorationOptions& options() const { return o_; }
  const std::vector<std::pair<double, double>>& blacklist() const { return blacklist_; }
  /// The start time (s) once the first update came (a restarted process resumes with it).
  std::optional<double> start_time() const { return t0_ < 0 ? std::nullopt : std::optional(t0_); }
  /// A restarted process continues the run that started at t0 from home (before its first
  /// update): the time limit counts from t0, home stays, the look-around is not repeated.
  void resume(double t0, const Pose2& home);

 private:
  bool plan_to(const CostGrid& c, const OccupancyGrid& map, const Pose2& pose, int gx, int gy,
               ExplorationOutput& out);
  bool path_blocked(const CostGrid& c) const;
  /// The exploring state's step: progress check, then (when due) the next frontier or home.
  void explore(const OccupancyGrid& map, const CostGrid& c, const Pose2& pose, double t,
               ExplorationOutput& out);
  /// Reachable, not blacklisted frontiers, best first (reported in out).
  std::vector<Frontier> candidate_frontiers(const OccupancyGrid& map, const CostGrid& c,
                                            const Pose2& pose, ExplorationOutput& out) const;
  void return_home(const OccupancyGrid& map, const CostGrid& c, const Pose2& pose, double t,
                   ExplorationOutput& out);
  double remaining_length(const Pose2& pose) const;  ///< along path_ from the robot to its end
  ExplorationOptions o_;
  ExploreState state_ = ExploreState::kInitializing;
  Pose2 home_;
  double t0_ = -1, last_plan_ = -1e9, progress_t_ = 0, best_dist_ = 1e9;
  Pose2 still_pose_;  ///< where the robot has stood since still_t_
  double still_t_ = 0;
  double resent_for_ = -1;  ///< the still_t_ of the stand the path was resent for
  bool have_target_ = false;
  double tx_ = 0, ty_ = 0;
  std::vector<Pose2> path_;
  std::vector<std::pair<double, double>> blacklist_;
  std::vector<std::pair<double, double>> no_progress_;  ///< the blacklist entries from timeouts
  bool retried_ = false;
  AStar astar_;
};

/// The exploration's start on disk, for a restarted process (a text file: "mbot-exploration-
/// checkpoint 1", "t0 S", "home X Y THETA"). write: throws std::runtime_error; read: nullopt
/// with why set for a missing or bad file.
void write_exploration_checkpoint(const std::string& path, double t0, const Pose2& home);
std::optional<std::pair<double, Pose2>> read_exploration_checkpoint(const std::string& path,
                                                                    std::string& why);

/// A process's checkpoint file ("" = none): read when made (if it exists), applied before the
/// first update when it is this run's (started before now, within the time limit), written once
/// the run has started.
class ExplorationCheckpoint {
 public:
  explicit ExplorationCheckpoint(std::string path);
  /// ex.update with the checkpoint applied before it and written after it; notes gets what a
  /// user should read.
  ExplorationOutput update(Exploration& ex, const OccupancyGrid& map, const Pose2& pose, double t,
                           std::vector<std::string>& notes);
  /// A clean stop: the file goes (a later run must not continue this one).
  void remove() const;

 private:
  std::string path_, read_note_;
  std::optional<std::pair<double, Pose2>> saved_;
  bool written_ = false;
};

}  // namespace mbot::planning
