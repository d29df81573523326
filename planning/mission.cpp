// Mission judgement (see mission.hpp).
#include "planning/mission.hpp"

#include <fmt/format.h>

#include <deque>

#include "planning/astar.hpp"

namespace mbot::planning {

settings::Fields mission_fields(MissionOptions& o) {
  settings::Fields f;
  f.num("success_radius", o.success_radius, "--success-radius",
        "m: the true final pose this close to the start counts as home", 1e-4, 10)
      .num("coverage_robot_radius", o.coverage_robot_radius, "",
           "m: free space reachable with this radius counts for coverage", 0, 2)
      .num("min_coverage", o.min_coverage, "",
           "share of that free space SLAM's map must have free for success (task 3)", 0, 1);
  return f;
}

Unexplored unexplored_cells(const OccupancyGrid& g, const Pose2& start,
                            const OccupancyGrid& slam_map, double robot_radius) {
  DistanceGridOptions dopt;
  dopt.robot_radius = robot_radius;
  dopt.unknown_is_obstacle = true;
  const auto cg = make_cost_grid(g, dopt);
  Unexplored out;
  std::vector<uint8_t> seen(g.cells.size(), 0);
  std::deque<int> q;
  const int s = g.cell_y(start.y) * g.width + g.cell_x(start.x);
  if (!cg.blocked[s]) seen[s] = 1, q.push_back(s);
  const Pose2 inv = inverse(start);
  while (!q.empty()) {
    const int i = q.front();
    q.pop_front();
    ++out.reachable;
    const int x = i % g.width, y = i / g.width;
    const Pose2 p = compose(inv, Pose2{g.center_x(x), g.center_y(y), 0});
    const int mx = slam_map.cell_x(p.x), my = slam_map.cell_y(p.y);
    const int8_t v = slam_map.in_bounds(mx, my) ? slam_map.at(mx, my) : int8_t{0};
    if (v >= 0) (v > 0 ? out.walled : out.unseen).push_back({g.center_x(x), g.center_y(y)});
    for (int k = 0; k < 4; ++k) {
      const int nx = x + (k == 0) - (k == 1), ny = y + (k == 2) - (k == 3);
      if (nx < 0 || ny < 0 || nx >= g.width || ny >= g.height) continue;
      const int j = ny * g.width + nx;
      if (seen[j] || cg.blocked[j]) continue;
      seen[j] = 1;
      q.push_back(j);
    }
  }
  return out;
}

double Unexplored::coverage() const {
  const size_t missed = unseen.size() + walled.size();
  return reachable ? static_cast<double>(reachable - missed) / static_cast<double>(reachable) : 0;
}

double explored_coverage(const OccupancyGrid& g, const Pose2& start, const OccupancyGrid& slam_map,
                         double robot_radius) {
  return unexplored_cells(g, start, slam_map, robot_radius).coverage();
}

void add_unexplored(Plot& p, const Unexplored& u) {
  const auto layer = [&](const std::vector<std::pair<double, double>>& cells, Color c,
                         const char* what) {
    if (cells.empty()) return;
    Series s;
    s.lines = false;
    s.color = c;
    s.label = fmt::format("{} ({} cells)", what, cells.size());
    for (const auto& [x, y] : cells) s.x.push_back(x), s.y.push_back(y);
    p.add(std::move(s));
  };
  layer(u.unseen, colors::kCyan, "not seen");
  layer(u.walled, colors::kRed, "wall where free");
}

}  // namespace mbot::planning
