// What the camera has looked at, for the whole-map pallet search of task 4 (task_machine.hpp):
// the map cells inside the part of each frame in which a pallet is detected (within a range,
// inside a sector about the heading, up to the first wall on each ray), and from them the places
// a pallet could still be hidden in: known-free cells whose whole pallet footprint around them
// the camera has not looked at. Pure library (a map and poses in).
#pragma once

#include <cstdint>
#include <vector>

#include "common/geometry.hpp"
#include "common/occupancy_grid.hpp"

namespace mbot::mission {

struct CoverageOptions {
  double range_m = 1.8;  ///< a pallet this close in the sector is detected (the large tag: 2-2.75 m)
  double half_angle_deg = 25;  ///< the sector's half width (the camera's is 31: a margin at the edge)
  int8_t wall = 0;  ///< log-odds above this ends a ray (the planner's obstacle threshold)
};

class CameraCoverage {
 public:
  explicit CameraCoverage(const CoverageOptions& o = {}) : o_(o) {}
  /// Marks what a camera at `pose` (looking along its heading) saw on `map`. The marks follow the
  /// map: a map of another extent or resolution takes them over cell by cell by position.
  void mark(const OccupancyGrid& map, const Pose2& pose);
  /// Whether the cell of `map` at (x, y) (world) has been looked at.
  bool looked(const OccupancyGrid& map, double x, double y) const;
  /// Per cell of `map` (row-major): 1 where a pallet of half sizes (hx, hy) could be hidden with
  /// its centre there: the cell known free (log-odds < 0), and no cell of the footprint around it,
  /// in any orientation (the circle of radius min(hx, hy)), occupied or looked at.
  std::vector<uint8_t> hiding(const OccupancyGrid& map, double hx, double hy) const;
  /// How many hiding cells a full turn at (x, y) would look at (rays within range, up to walls).
  int in_view(const OccupancyGrid& map, const std::vector<uint8_t>& hiding, double x,
              double y) const;
  /// Fraction of the known-free cells of `map` looked at.
  double looked_fraction(const OccupancyGrid& map) const;

 private:
  void adopt(const OccupancyGrid& map);  ///< takes the marks over to the map's geometry
  template <typename F>
  void cast(const OccupancyGrid& map, double x, double y, double a0, double a1, F&& visit) const;

  CoverageOptions o_;
  OccupancyGrid geom_;          ///< the geometry the marks are on (cells unused)
  std::vector<uint8_t> looked_;  ///< per cell of geom_
};

}  // namespace mbot::mission
