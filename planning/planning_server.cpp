// Motion planning server logic (see planning_server.hpp).
#include "planning/planning_server.hpp"

#include <cmath>

#include "planning/frontiers.hpp"

namespace mbot::planning {

DistanceGridOptions PlannerOptions::grid() const {
  DistanceGridOptions d;
  d.robot_radius = robot_radius;
  d.unknown_is_obstacle = !unknown_free;
  return d;
}

AStarOptions PlannerOptions::astar() const {
  AStarOptions a;
  a.proximity_weight = proximity_weight;
  a.band = band;
  a.exponent = exponent;
  return a;
}

bool PlanningServer::set_map(OccupancyGrid g) {
  const bool resized = map_ && (g.width != map_->width || g.height != map_->height);
  map_ = std::move(g);
  cost_.reset();
  return resized;
}

PlanAnswer PlanningServer::plan(const Pose2& goal, const std::string& map_channel,
                                const std::string& pose_channel) {
  PlanAnswer a;
  auto fail = [&](const std::string& why) {
    a.reason = why;
    return a;
  };
  if (!std::isfinite(goal.x) || !std::isfinite(goal.y) || !std::isfinite(goal.theta))
    return fail("goal is not finite");
  if (!map_) return fail("no map yet (nothing received on " + map_channel + ")");
  if (!pose_) return fail("no pose yet (nothing received on " + pose_channel + ")");
  if (!cost_) cost_ = make_cost_grid(fill_ray_gaps(*map_), o_.grid());
  const int gx = map_->cell_x(goal.x), gy = map_->cell_y(goal.y);
  if (!map_->in_bounds(gx, gy)) return fail("goal outside the map");
  int sx = map_->cell_x(pose_->x), sy = map_->cell_y(pose_->y);
  if (!map_->in_bounds(sx, sy)) return fail("start (robot pose) outside the map");
  const auto s =
      nearest_free(*cost_, sx, sy, static_cast<int>(std::floor(o_.start_snap / map_->resolution)));
  if (s.first >= 0) sx = s.first, sy = s.second;
  const auto r = astar_.plan(*cost_, sx, sy, gx, gy, o_.astar());
  a.expansions = r.expansions;
  if (!r.found) return fail(r.reason);
  auto path = simplify_path(*cost_, r.cells, o_.robot_radius + o_.clearance_margin);
  const Pose2& p = *pose_;
  path.front() = {p.x, p.y,
                  path.size() > 1 ? std::atan2(path[1].y - p.y, path[1].x - p.x) : p.theta};
  if (path.size() == 1)
    path.push_back(goal);
  else
    path.back() = goal;
  a.found = true;
  a.reason = "ok";
  a.min_clearance_m = path_clearance(*cost_, path);
  a.path = std::move(path);
  return a;
}

}  // namespace mbot::planning
