// OccupancyGrid <-> occupancy_grid_t (SLAM_MAP), with the checks a received map needs.
#pragma once

#include <mbot_lcm_msgs/occupancy_grid_t.hpp>

#include "common/occupancy_grid.hpp"

namespace mbot {
mbot_lcm_msgs::occupancy_grid_t to_lcm(const OccupancyGrid& g, int64_t utime);
/// Throws MapError when the message is not a usable grid (non-positive or huge dimensions,
/// num_cells != width * height, non-finite origin or resolution).
OccupancyGrid grid_from_lcm(const mbot_lcm_msgs::occupancy_grid_t& m);
}  // namespace mbot
