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
  /// m from the cell's centre to the nearest point of an obstacle cell (its square, not its
  /// centre: the physical clearance); empty: no proximity cost
  std::vector<float> distance;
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
/// Obstacle distance grid (exact Euclidean distance to the obstacle cells' squares) from an
/// occupancy grid.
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
  bool jps = false;        ///< jump point search was used
};

constexpr double kSqrt2 = 1.4142135623730951;
/// Octile distance (8-connected moves, diagonal sqrt(2)): the A* heuristic.
inline double octile(int dx, int dy) {
  dx = dx < 0 ? -dx : dx, dy = dy < 0 ? -dy : dy;
  return dx > dy ? (dx - dy) + kSqrt2 * dy : (dy - dx) + kSqrt2 * dx;
}

class AStar {
 public:
  AStarResult plan(const CostGrid& grid, int sx, int sy, int gx, int gy,
                   const AStarOptions& o = {});
  /// Bytes held by the search state (node records, move masks, open list capacity).
  size_t memory_bytes() const {
    size_t b = nodes_.capacity() * sizeof(Node) + moves_.capacity() + free_.capacity() +
               heap_.capacity() * sizeof(Entry);
    for (const auto& v : stop_) b += v.capacity() * sizeof(uint64_t);
    b += (seen_.capacity() + closed_.capacity() + free_bits_.capacity()) * sizeof(uint64_t);
    return b;
  }

 private:
  void prepare(const CostGrid& grid);
  void prepare_jps();
  bool jps_ready_ = false;
  bool search_jps(int32_t goal, int gx, int gy, AStarResult& r);
  /// Plain A* (8-connected, no corner cutting, optional proximity cost) from the heap's start.
  bool search_plain(const CostGrid& grid, int32_t goal, int gx, int gy, const AStarOptions& o,
                    bool prox, AStarResult& r);
  /// Fills r.cells, cost and length from the parent chain of goal.
  void reconstruct(int32_t goal, AStarResult& r) const;
  /// Next jump point from padded (x, y) along dir (0 +x, 1 -x, 2 +y, 3 -y); false: none.
  bool jump_straight(int x, int y, int dir, int& ox, int& oy) const;
  bool jump_diagonal(int x, int y, int ux, int uy, int& ox, int& oy) const;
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
  // Jump point search: per row (for +x/-x) and per column (+y/-y) bit sets of the cells where a
  // straight jump stops (blocked, or a forced neighbour), scanned 64 cells at a time.
  std::vector<uint64_t> stop_[4];
  int words_row_ = 0, words_col_ = 0;
  int jgx_ = 0, jgy_ = 0;                ///< padded goal cell of the running search
  std::vector<uint64_t> seen_, closed_;  ///< jump point search: per-cell bits (cache-friendly)
  std::vector<uint64_t> free_bits_;      ///< free_ as bits (fits in L1 for 512 x 512)
  bool is_free(int32_t i) const { return (free_bits_[i >> 6] >> (i & 63)) & 1; }
  uint64_t prepared_version_ = 0;
  int pw_ = 0, ph_ = 0;
  uint32_t gen_ = 0;
  struct Entry {
    /// Ordering key: the bits of f (a non-negative double orders like its bit pattern) with
    /// the lowest 12 mantissa bits replaced by a quantized h, so ties on f go to the smaller h
    /// (the deeper node: fewer expansions). The change to f is below 1e-12 relative.
    uint64_t key;
    uint16_t x, y;  ///< padded cell
  };
  static uint64_t make_key(double f, double h);

  // 4-ary min-heap with lazy deletion (a node's stale entries pop after it is closed)
  void heap_push(const Entry& e);
  Entry heap_pop();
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

/// Clearance where it was possible: the minimum distance to an obstacle along the polyline over
/// the samples where the corridor is wide enough for `want` (some cell within `want` of the
/// sample has at least `want` + one cell of clearance), leaving out the parts within `want` of
/// the start and of the goal (their poses may themselves be near a wall). +inf when no sample
/// qualifies.
double wide_corridor_clearance(const CostGrid& grid, const std::vector<Pose2>& path, double want);

}  // namespace mbot::planning
