// A* on an 8-connected grid with the octile heuristic (exact for the pure case, so the first path
// to the goal is optimal), no corner cutting (a diagonal move needs both side cells free), and an
// optional obstacle-proximity cost: within `band` of an obstacle a step costs extra
// weight * ((band - d) / band)^exponent per unit length (the course's (max_dist - d)^exponent
// form). Cells closer than the robot radius to an obstacle are blocked. Memory is reused across
// queries (generation stamps, no clearing), and an unreachable goal is answered after the reachable
// part is exhausted, never by running out of memory.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/geometry.hpp"
#include "common/occupancy_grid.hpp"

namespace mbot::planning {

/// Passability plus distance to the nearest obstacle (m) for every cell.
struct CostGrid {
  int width = 0, height = 0;
  double resolution = 1.0, origin_x = 0, origin_y = 0;
  std::vector<uint8_t> blocked;  ///< 1 = cannot be entered
  std::vector<float> distance;   ///< m to the nearest obstacle (empty: no proximity cost)
  /// Identity for AStar's cached move masks: make_cost_grid and the readers set a fresh value;
  /// 0 (hand-built grids) means "rebuild every time". Change it (next_version()) after editing.
  uint64_t version = 0;
};
uint64_t next_version();

struct DistanceGridOptions {
  int occupied_threshold = 0;  ///< log-odds above this is an obstacle
  bool unknown_is_obstacle = true;
  double robot_radius = 0.10;  ///< cells nearer than this to an obstacle are blocked
};
/// Obstacle distance grid (exact Euclidean distance transform) from an occupancy grid.
CostGrid make_cost_grid(const OccupancyGrid& g, const DistanceGridOptions& o);

struct AStarOptions {
  double proximity_weight = 0.0;  ///< 0: pure octile A*
  double band = 0.3;              ///< m
  double exponent = 2.0;
  /// Pure octile case only: jump point search without corner cutting (Harabor & Grastien 2014),
  /// the same optimal lengths with far fewer heap operations. Ignored with a proximity cost.
  bool jump_points = true;
};

struct AStarResult {
  bool found = false;
  std::string reason;                      ///< why not, when not found
  std::vector<std::pair<int, int>> cells;  ///< start .. goal
  double cost = 0;                         ///< path cost (cells; includes proximity terms)
  double length = 0;                       ///< geometric length in cells
  int64_t expansions = 0;  ///< nodes expanded (jump points when jump point search ran)
  bool jps = false;         ///< jump point search was used
  double time_us = 0;
};

class AStar {
 public:
  AStarResult plan(const CostGrid& grid, int sx, int sy, int gx, int gy,
                   const AStarOptions& o = {});
  /// Bytes held by the search state (node records, move masks, open list capacity).
  size_t memory_bytes() const {
    return nodes_.capacity() * sizeof(Node) + moves_.capacity() + free_.capacity() +
           heap_.capacity() * sizeof(Entry);
  }

 private:
  void prepare(const CostGrid& grid);
  bool search_jps(int32_t goal, int gx, int gy, AStarResult& r);
  int32_t jump_straight(int32_t c, int32_t d, int32_t side, int32_t goal) const;
  int32_t jump_diagonal(int32_t c, int32_t dx, int32_t dy, int32_t goal) const;
  // Search state on a grid padded by one blocked cell on every side (no bounds checks), one
  // 16-byte record per cell so an expansion touches one cache line per neighbour.
  struct Node {
    double g;
    int32_t parent;
    uint32_t stamp;  ///< generation * 2 (+1 when closed)
  };
  std::vector<Node> nodes_;
  std::vector<uint8_t> moves_;  ///< per padded cell: bit k set = move k allowed (incl. corner rule)
  std::vector<uint8_t> free_;   ///< per padded cell: 1 = free (the padding is blocked)
  uint64_t prepared_version_ = 0;
  int pw_ = 0, ph_ = 0;
  uint32_t gen_ = 0;
  struct Entry {
    double f;
    double g;
    int32_t node;
  };
  std::vector<Entry> heap_;
};

/// The free cell nearest to (x, y) in Chebyshev rings up to max_ring cells; {-1, -1} if none.
std::pair<int, int> nearest_free(const CostGrid& c, int x, int y, int max_ring = 11);

/// Waypoints: drops intermediate cells where the straight segment keeps at least `clearance` (m)
/// from obstacles, and sets each waypoint's heading along the path. World coordinates.
std::vector<Pose2> simplify_path(const CostGrid& grid,
                                 const std::vector<std::pair<int, int>>& cells, double clearance);

/// Minimum distance (m) to an obstacle along the polyline, sampled every quarter cell.
double path_clearance(const CostGrid& grid, const std::vector<Pose2>& path);

}  // namespace mbot::planning
