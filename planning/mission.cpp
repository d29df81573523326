// Mission judgement (see mission.hpp).
#include "planning/mission.hpp"

#include <deque>

#include "planning/astar.hpp"

namespace mbot::planning {

settings::Fields mission_fields(MissionOptions& o) {
  settings::Fields f;
  f.num("success_radius", o.success_radius, "--success-radius",
        "m: the true final pose this close to the start counts as home", 1e-4, 10)
      .num("coverage_robot_radius", o.coverage_robot_radius, "",
           "m: free space reachable with this radius counts for coverage", 0, 2);
  return f;
}

double explored_coverage(const OccupancyGrid& g, const Pose2& start, const OccupancyGrid& slam_map,
                         double robot_radius) {
  DistanceGridOptions dopt;
  dopt.robot_radius = robot_radius;
  dopt.unknown_is_obstacle = true;
  const auto cg = make_cost_grid(g, dopt);
  std::vector<uint8_t> seen(g.cells.size(), 0);
  std::deque<int> q;
  const int s = g.cell_y(start.y) * g.width + g.cell_x(start.x);
  if (!cg.blocked[s]) seen[s] = 1, q.push_back(s);
  int reach = 0, known = 0;
  const Pose2 inv = inverse(start);
  while (!q.empty()) {
    const int i = q.front();
    q.pop_front();
    ++reach;
    const int x = i % g.width, y = i / g.width;
    const Pose2 p = compose(inv, Pose2{g.center_x(x), g.center_y(y), 0});
    const int mx = slam_map.cell_x(p.x), my = slam_map.cell_y(p.y);
    if (slam_map.in_bounds(mx, my) && slam_map.at(mx, my) < 0) ++known;
    for (int k = 0; k < 4; ++k) {
      const int nx = x + (k == 0) - (k == 1), ny = y + (k == 2) - (k == 3);
      if (nx < 0 || ny < 0 || nx >= g.width || ny >= g.height) continue;
      const int j = ny * g.width + nx;
      if (seen[j] || cg.blocked[j]) continue;
      seen[j] = 1;
      q.push_back(j);
    }
  }
  return reach ? static_cast<double>(known) / reach : 0;
}

}  // namespace mbot::planning
