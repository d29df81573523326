// The motion planning server's logic without the bus: it keeps the latest map and pose and
// answers a goal with a safe path (A* on the obstacle distance grid, simplified with a clearance
// margin) or the reason there is none. A start within the robot radius of a wall (SLAM noise) is
// moved to the nearest free cell within start_snap; a goal in collision is refused.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/geometry.hpp"
#include "common/occupancy_grid.hpp"
#include "planning/astar.hpp"

namespace mbot::planning {

struct PlannerOptions {
  /// m: cells nearer to an obstacle's face are blocked (0.11: as exploration's)
  double robot_radius = 0.11;
  bool unknown_free = false;                                   ///< plan through unknown cells
  double proximity_weight = 5.0, band = 0.35, exponent = 2.0;  ///< proximity cost (astar.hpp)
  double start_snap = 0.10;        ///< m: how far a start in collision may be moved
  double clearance_margin = 0.05;  ///< m beyond the robot radius that simplification keeps
  DistanceGridOptions grid() const;
  AStarOptions astar() const;
};

struct PlanAnswer {
  bool found = false;
  std::string reason;  ///< "ok", or why there is no path
  std::vector<Pose2> path;
  int64_t expansions = 0;
  double min_clearance_m = 0;
};

class PlanningServer {
 public:
  explicit PlanningServer(const PlannerOptions& o) : o_(o) {}
  /// A new map (the cost grid is rebuilt on the next request). Returns true when its size changed.
  bool set_map(OccupancyGrid map);
  void set_pose(const Pose2& p) { pose_ = p; }
  /// map_channel/pose_channel name what is missing in the reason.
  PlanAnswer plan(const Pose2& goal, const std::string& map_channel = "SLAM_MAP",
                  const std::string& pose_channel = "SLAM_POSE");
  const PlannerOptions& options() const { return o_; }

 private:
  PlannerOptions o_;
  std::optional<OccupancyGrid> map_;
  std::optional<CostGrid> cost_;
  std::optional<Pose2> pose_;
  AStar astar_;
};

}  // namespace mbot::planning
