// The mission state machine's search for pallets (task_machine.hpp): at viewpoints over a task's
// search region (task 2), or, with no region (task 4, a pallet not seen while exploring), where
// the camera has not looked yet (camera_coverage.hpp), then, if a pallet is still missing, at
// every viewpoint of a grid over the map.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <deque>

#include "mission/task_machine.hpp"
#include "planning/astar.hpp"

namespace mbot::mission {

namespace {

// Steps (4-connected) from the cell (sx, sy) over the cells not blocked; -1: unreachable.
std::vector<int> steps_from(const planning::CostGrid& c, int sx, int sy) {
  std::vector<int> d(c.blocked.size(), -1);
  if (sx < 0 || sy < 0 || sx >= c.width || sy >= c.height) return d;
  std::deque<std::pair<int, int>> q{{sx, sy}};
  d[static_cast<size_t>(sy) * c.width + sx] = 0;
  while (!q.empty()) {
    const auto [x, y] = q.front();
    q.pop_front();
    const int here = d[static_cast<size_t>(y) * c.width + x];
    for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
      const int nx = x + dx, ny = y + dy;
      if (nx < 0 || ny < 0 || nx >= c.width || ny >= c.height) continue;
      const size_t i = static_cast<size_t>(ny) * c.width + nx;
      if (c.blocked[i] || d[i] >= 0) continue;
      d[i] = here + 1;
      q.push_back({nx, ny});
    }
  }
  return d;
}

}  // namespace

std::vector<Pose2> TaskMachine::search_viewpoints(const Pose2& from) const {
  std::vector<Pose2> v;
  if (!map_) return v;
  std::vector<std::pair<double, double>> pts;
  if (task_.search) {  // the region's centre and quarter points
    const Region& r = *task_.search;
    const double cx = (r.x0 + r.x1) / 2, cy = (r.y0 + r.y1) / 2;
    const double qx = (r.x1 - r.x0) / 4, qy = (r.y1 - r.y0) / 4;
    pts = {
        {cx, cy}, {cx - qx, cy - qy}, {cx + qx, cy - qy}, {cx + qx, cy + qy}, {cx - qx, cy + qy}};
  } else {  // no region (task 4): a grid over the known free space, nearest first
    const double step = o_.search_spacing_m;
    const int k = std::max(1, static_cast<int>(std::round(step / map_->resolution)));
    for (int y = k / 2; y < map_->height; y += k)
      for (int x = k / 2; x < map_->width; x += k)
        pts.push_back({map_->center_x(x), map_->center_y(y)});
  }
  const planning::CostGrid c = planning::make_cost_grid(painted_map(false), o_.planner.grid());
  for (const auto& [px, py] : pts) {
    const int gx = map_->cell_x(px), gy = map_->cell_y(py);
    if (!map_->in_bounds(gx, gy)) continue;
    const int ring =
        static_cast<int>((task_.search ? 0.5 : o_.search_spacing_m / 3) / map_->resolution);
    const auto f = planning::nearest_free(c, gx, gy, ring);
    if (f.first < 0 || (!task_.search && map_->at(f.first, f.second) >= 0)) continue;  // known free
    const Pose2 at{map_->center_x(f.first), map_->center_y(f.second), 0};
    if (!pallet_in_sweep(at)) v.push_back(at);  // turning there, the forks would hit a pallet
  }
  if (task_.search) return v;
  std::vector<Pose2> order;  // greedy nearest neighbour from the robot
  Pose2 at = from;
  while (!v.empty()) {
    auto it = std::min_element(v.begin(), v.end(), [&](const Pose2& a, const Pose2& b) {
      return std::hypot(a.x - at.x, a.y - at.y) < std::hypot(b.x - at.x, b.y - at.y);
    });
    at = *it;
    order.push_back(*it);
    v.erase(it);
  }
  return order;
}

std::vector<uint8_t> TaskMachine::hiding_places(const OccupancyGrid& painted) const {
  const forklift::PalletGeometry geom;
  return coverage_.hiding(painted, geom.size_x / 2, geom.size_y / 2);
}

std::optional<Pose2> TaskMachine::next_viewpoint(const MachineInputs& in) {
  const Pose2& from = in.pose;
  if (!map_) return std::nullopt;
  const OccupancyGrid g = painted_map(false);
  const std::vector<uint8_t> hide = hiding_places(g);
  const planning::CostGrid c = planning::make_cost_grid(g, o_.planner.grid());
  // candidates: a grid over the free space, and a place near each grid block's hiding cells
  const int k = std::max(1, static_cast<int>(std::round(o_.search_spacing_m / g.resolution)));
  std::vector<std::pair<int, int>> near;
  for (int y = k / 2; y < g.height; y += k)
    for (int x = k / 2; x < g.width; x += k) near.push_back({x, y});
  std::vector<uint8_t> block(static_cast<size_t>(g.width / k + 1) * (g.height / k + 1), 0);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      uint8_t& b = block[static_cast<size_t>(y / k) * (g.width / k + 1) + x / k];
      if (hide[static_cast<size_t>(y) * g.width + x] && !b) b = 1, near.push_back({x, y});
    }
  const auto start = planning::nearest_free(c, g.cell_x(from.x), g.cell_y(from.y), 10);
  const std::vector<int> steps = steps_from(c, start.first, start.second);
  std::vector<std::pair<int, Pose2>> cand;  // (steps from the robot, viewpoint)
  const int ring = static_cast<int>(o_.search_spacing_m / 3 / g.resolution);
  for (const auto& [px, py] : near) {
    const auto f = planning::nearest_free(c, px, py, ring);
    if (f.first < 0 || g.at(f.first, f.second) >= 0) continue;  // known free
    const int s = steps[static_cast<size_t>(f.second) * g.width + f.first];
    const Pose2 at{g.center_x(f.first), g.center_y(f.second), 0};
    const bool visited = std::any_of(viewpoints_.begin(), viewpoints_.end(), [&](const Pose2& v) {
      return std::hypot(v.x - at.x, v.y - at.y) < o_.search_spacing_m / 4;
    });
    if (s >= 0 && !visited && !pallet_in_sweep(at)) cand.push_back({s, at});
  }
  // the most places in view per metre driven, a full turn counted as search_spacing_m more
  double best = 0;
  std::optional<Pose2> pick;
  int best_n = 0, best_s = 0;
  for (const auto& [s, at] : cand) {
    const int n = coverage_.in_view(g, hide, at.x, at.y);
    const double score = n / (s * g.resolution + o_.search_spacing_m);
    if (n > 0 && score > best) best = score, pick = at, best_n = n, best_s = s;
  }
  if (pick)
    log_.push_back(fmt::format(
        "{:.1f} s: viewpoint {} at ({:.2f}, {:.2f}), {:.1f} m away: {} places a pallet could "
        "hide in view, {:.0f}% of the free space looked at",
        in.t_s, viewpoints_.size() + 1, pick->x, pick->y, best_s * g.resolution, best_n,
        100 * coverage_.looked_fraction(*map_)));
  return pick;
}

void TaskMachine::step_search(const MachineInputs& in, MachineOutput& out) {
  if (KnownPallet* p = target(in.pose)) {
    enter(MissionState::kApproach, in,
          fmt::format("pallet {} at ({:.2f}, {:.2f})", p->id, p->pose.x, p->pose.y));
    return;
  }
  if (viewpoint_ < 0 || looking_) {  // look around here first, then at each viewpoint
    if (!looking_) {
      looking_ = true, turned_ = 0, viewpoint_ = 0, exhaustive_ = false;
      viewpoints_ = task_.search ? search_viewpoints(in.pose) : std::vector<Pose2>{};
      if (const auto id = pallet_in_sweep(in.pose)) {
        log_.push_back(fmt::format("{:.1f} s: not looking around here: pallet {} within the "
                                   "forks' reach",
                                   in.t_s, *id));
        looking_ = false;
        return;
      }
      if (!task_.search && map_) {
        const OccupancyGrid g = painted_map(false);
        if (coverage_.in_view(g, hiding_places(g), in.pose.x, in.pose.y) == 0) {
          log_.push_back(fmt::format("{:.1f} s: not looking around here: the camera has looked "
                                     "at everything in view",
                                     in.t_s));
          looking_ = false;
          return;
        }
      }
    }
    out.direct = true;
    out.w = o_.search_w;
    if (turned_ >= 2 * kPi) looking_ = false, reset_goal();
    return;
  }
  auto& vps = viewpoints_;
  const bool guided = !task_.search && !exhaustive_;
  if (guided && viewpoint_ >= static_cast<int>(vps.size()))
    if (const auto v = next_viewpoint(in)) vps.push_back(*v);
  if (viewpoint_ >= static_cast<int>(vps.size())) {
    if (task_.kind != TaskKind::kWarehouse) {
      fail(in, "no pallet found in the search region");
    } else if (!exhaustive_) {  // the coverage may be wrong (a frame missed a pallet): all again
      exhaustive_ = true, viewpoint_ = 0, vps = search_viewpoints(in.pose);
      log_.push_back(fmt::format("{:.1f} s: the camera has looked everywhere it can, {} of {} "
                                 "pallets found: every viewpoint of the grid again ({})",
                                 in.t_s, known_.size(), expected_pallets(), vps.size()));
    } else {
      enter(MissionState::kHome, in,
            fmt::format("searched everywhere: {} of {} pallets found", known_.size(),
                        expected_pallets()));
    }
    return;
  }
  switch (go_to(in, out, vps[viewpoint_], false, false)) {
    case Go::kReached:  // look around (unless a pallet seen on the way is within the sweep)
      looking_ = !pallet_in_sweep(in.pose), turned_ = 0, ++viewpoint_;
      break;
    case Go::kFailed:
      log_.push_back(
          fmt::format("{:.1f} s: viewpoint {} skipped: {}", in.t_s, viewpoint_ + 1, last_reason_));
      ++viewpoint_;
      reset_goal();
      break;
    case Go::kGoing:
      break;
  }
}

}  // namespace mbot::mission
