// occupancy_grid_t conversions.
#include "common/occupancy_grid_lcm.hpp"

#include <fmt/format.h>

#include <cmath>

namespace mbot {

mbot_lcm_msgs::occupancy_grid_t to_lcm(const OccupancyGrid& g, int64_t utime) {
  mbot_lcm_msgs::occupancy_grid_t m{};
  m.utime = utime;
  m.origin_x = static_cast<float>(g.origin_x);
  m.origin_y = static_cast<float>(g.origin_y);
  m.meters_per_cell = static_cast<float>(g.resolution);
  m.width = g.width;
  m.height = g.height;
  m.num_cells = static_cast<int32_t>(g.cells.size());
  m.cells = g.cells;
  return m;
}

OccupancyGrid grid_from_lcm(const mbot_lcm_msgs::occupancy_grid_t& m) {
  if (m.width <= 0 || m.height <= 0 || m.width > 20000 || m.height > 20000)
    throw MapError(fmt::format("map message: bad size {} x {}", m.width, m.height));
  if (static_cast<int64_t>(m.width) * m.height != m.num_cells ||
      m.cells.size() != static_cast<size_t>(m.num_cells))
    throw MapError(fmt::format("map message: {} cells for {} x {}", m.cells.size(), m.width,
                               m.height));
  if (!std::isfinite(m.origin_x) || !std::isfinite(m.origin_y) ||
      !std::isfinite(m.meters_per_cell) || m.meters_per_cell <= 0)
    throw MapError("map message: non-finite origin or bad resolution");
  OccupancyGrid g;
  g.origin_x = m.origin_x, g.origin_y = m.origin_y, g.resolution = m.meters_per_cell;
  g.width = m.width, g.height = m.height;
  g.cells = m.cells;
  return g;
}

}  // namespace mbot
