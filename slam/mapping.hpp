// Occupancy grid mapping in int8 log-odds (Thrun et al., Probabilistic Robotics, ch. 9): each beam
// adds `hit` to its end cell and subtracts `miss` from the cells it passes (Bresenham), values
// saturate at [-127, 127]. Beams longer than max_range (default 5 m, as the BotLab report) only
// clear space up to max_range.
#pragma once

#include <cstdint>
#include <vector>

#include "common/geometry.hpp"
#include "common/occupancy_grid.hpp"
#include "slam/scan.hpp"

namespace mbot::slam {

struct MapperOptions {
  int hit = 6;             ///< log-odds added to the end cell of a beam that hits
  int miss = 2;            ///< log-odds subtracted from every cell a beam passes
  double max_range = 5.0;  ///< m
  void validate() const;
};

class Mapper {
 public:
  explicit Mapper(const MapperOptions& o = {}) : o_(o) { o_.validate(); }
  /// Beams in the frame of `pose` (see beams_in_reference_frame).
  /// Cells with a nonzero entry in `frozen` (same size as the grid) are left as they are.
  void update(OccupancyGrid& grid, const Pose2& pose, const std::vector<BeamPoint>& beams,
              const std::vector<uint8_t>* frozen = nullptr) const;
  const MapperOptions& options() const { return o_; }

 private:
  MapperOptions o_;
};

/// Cells from (x0, y0) to (x1, y1) inclusive (Bresenham).
void bresenham(int x0, int y0, int x1, int y1, std::vector<std::pair<int, int>>& out);

}  // namespace mbot::slam
