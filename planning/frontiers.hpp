// Frontiers (Yamauchi 1997): unknown cells that touch known free space, grouped into 8-connected
// components; only components of at least min_cells that the robot can reach count.
#pragma once

#include <vector>

#include "common/geometry.hpp"
#include "common/occupancy_grid.hpp"
#include "planning/astar.hpp"

namespace mbot::planning {

struct Frontier {
  std::vector<std::pair<int, int>> cells;
  double cx = 0, cy = 0;             ///< centroid (world)
  std::pair<int, int> goal{-1, -1};  ///< reachable free cell nearest the centroid, to drive to
  double travel = 0;                 ///< path length to goal (m)
};

struct FrontierOptions {
  int min_cells = 4;
  int free_threshold = 0;  ///< log-odds below this is free
};

/// Fills the unknown speckle between diverging lidar rays: an unknown cell with known-free cells
/// on two opposite sides (or three of its four neighbours) becomes free. Applied `passes` times.
OccupancyGrid fill_ray_gaps(const OccupancyGrid& map, int passes = 2);

/// All frontier components (no reachability filter).
std::vector<Frontier> find_frontiers(const OccupancyGrid& map, const FrontierOptions& o);

/// Keeps frontiers with a free, reachable cell next to them (BFS over unblocked cells of the cost
/// grid from the robot's cell) that sees the frontier (no cell above wall_logodds on the line
/// between them); fills goal and travel. wall_logodds 0: any occupied cell blocks the view (64,
/// letting a few stray hits through, was measured and not kept: docs/planning.md).
/// search_m: how far from a frontier cell its goal may lie (at least the robot radius, since cells
/// that close to unknown space are blocked for planning).
std::vector<Frontier> reachable_frontiers(const OccupancyGrid& map, const CostGrid& cost, int rx,
                                          int ry, const std::vector<Frontier>& all,
                                          double search_m = 0.25, int wall_logodds = 0);

}  // namespace mbot::planning
