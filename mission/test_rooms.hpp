// The small maps the mission library's unit tests run on.
#pragma once

#include "common/occupancy_grid.hpp"

namespace mbot::mission::test {

/// A 4 m x 4 m room (5 cm cells, origin at its centre, free inside) walled on its border, and
/// the cells (x, y) for which inner(x, y) is true walled too.
template <typename Inner>
OccupancyGrid walled_room(Inner&& inner) {
  OccupancyGrid g(80, 80, 0.05, -2.0, -2.0, -100);
  for (int y = 0; y < 80; ++y)
    for (int x = 0; x < 80; ++x) {
      const bool border = x < 2 || y < 2 || x >= 78 || y >= 78;
      if (border || inner(x, y)) g.at(x, y) = 100;
    }
  return g;
}

/// The room with nothing inside.
inline OccupancyGrid walled_room() {
  return walled_room([](int, int) { return false; });
}

}  // namespace mbot::mission::test
