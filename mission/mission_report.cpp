// A task's judge and report (mission_report.hpp).
#include "mission/mission_report.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "common/json_text.hpp"
#include "common/plot.hpp"

namespace mbot::mission {

void ThinnedPath::add(const Pose2& p) {
  if (!points_.empty() && distance(points_.back(), p) <= step_) return;
  points_.push_back(p);
  if (points_.size() < max_) return;
  size_t k = 0;
  for (size_t i = 0; i < points_.size(); i += 2) points_[k++] = points_[i];
  if (k && !(points_[k - 1].x == p.x && points_[k - 1].y == p.y)) points_[k++] = p;
  points_.resize(k);
  step_ *= 2;
}

using json = nlohmann::json;

json report_json(const TaskReport& r) {
  auto num = [](double v) { return v < 0 ? json(nullptr) : json(v); };
  return {{"task", r.task_number},
          {"name", r.task},
          {"file", r.file},
          {"world", r.world},
          {"seed", r.seed},
          {"success", r.success},
          {"time_s", r.time_s},
          {"delivered", r.delivered},
          {"stacked", r.stacked},
          {"collisions", r.collisions},
          {"pushes", r.pushes},
          {"drops", r.drops},
          {"home_err_m", num(r.home_err_m)},
          {"placement_err_m", num(r.placement_err_m)},
          {"waypoint_err_m", r.waypoint_err_m},
          {"coverage", num(r.coverage)},
          {"command_gaps", command_gaps_json(r.command_gaps)},
          {"stop_latency_s", r.stop_latency_s ? json(*r.stop_latency_s) : json(nullptr)},
          {"final_state", r.final_state},
          {"failure", r.success ? json(nullptr) : json(r.failure)}};
}

namespace {

const char* place_name(sim::PalletPlace p) {
  switch (p) {
    case sim::PalletPlace::kFloor:
      return "on the floor";
    case sim::PalletPlace::kCarried:
      return "carried";
    case sim::PalletPlace::kStacked:
      return "stacked";
    case sim::PalletPlace::kDropped:
      return "dropped";
  }
  return "?";
}

}  // namespace

OccupancyGrid given_map(const sim::World& w) {
  OccupancyGrid g = w.map;
  std::vector<uint8_t> seen(g.cells.size(), 0);
  std::vector<int> stack;
  const int sx = g.cell_x(w.start.x), sy = g.cell_y(w.start.y);
  if (g.in_bounds(sx, sy)) stack.push_back(sy * g.width + sx);
  while (!stack.empty()) {
    const int i = stack.back();
    stack.pop_back();
    if (seen[i] || g.cells[i] >= 0) continue;
    seen[i] = 1;
    const int x = i % g.width, y = i / g.width;
    if (x > 0) stack.push_back(i - 1);
    if (x + 1 < g.width) stack.push_back(i + 1);
    if (y > 0) stack.push_back(i - g.width);
    if (y + 1 < g.height) stack.push_back(i + g.width);
  }
  for (size_t i = 0; i < g.cells.size(); ++i)
    if (g.cells[i] < 0 && !seen[i]) g.cells[i] = 0;
  return g;
}

bool explores(const TaskSpec& t) {
  return t.kind == TaskKind::kExplore || t.kind == TaskKind::kWarehouse;
}

TaskSpec task_in_frame(const TaskSpec& t, const sim::World& w) {
  TaskSpec f = t;
  if (!explores(t)) return f;
  for (auto& p : f.waypoints) p = relative(w.start, p);
  for (auto& p : f.spots) p = relative(w.start, p);
  return f;
}

std::vector<sim::Zone> zones_in_frame(const TaskSpec& t, const sim::World& w) {
  std::vector<sim::Zone> z = w.zones;
  if (!explores(t)) return z;
  for (auto& q : z) {  // the centre moves; an axis-aligned box stays one (judged in the world)
    const Pose2 c = relative(w.start, {q.cx, q.cy, 0});
    q.cx = c.x, q.cy = c.y;
  }
  return z;
}

namespace {

// Tasks 2 and 4: pallets in the zone within 0.15 m of its centre, the stacks, the placement
// error (task 4: from the nearest spot; task 2: from the zone's centre), home (task 4).
bool judge_pallets(const TaskSpec& task, const sim::World& world, const JudgeInputs& in, bool done,
                   bool ok, TaskReport& r) {
  const sim::Zone& z = find_zone(world, task.zone);
  bool all_near = true;
  for (const auto& p : in.pallets) {
    const auto& q = p.spec.pose;
    const double e = std::hypot(q.x - z.cx, q.y - z.cy);
    const bool inside = std::abs(q.x - z.cx) <= z.w / 2 && std::abs(q.y - z.cy) <= z.h / 2 &&
                        p.place != sim::PalletPlace::kCarried &&
                        p.place != sim::PalletPlace::kDropped;
    all_near = all_near && inside && e <= 0.15;
    r.near += inside && e <= 0.15 ? 1 : 0;
    r.log.push_back(
        fmt::format("end: pallet {} at ({:.3f}, {:.3f}) {}, {:.3f} m from the zone's centre",
                    p.spec.id, q.x, q.y, place_name(p.place), e));
    if (!inside) continue;
    ++r.delivered;
    double err = task.spots.empty() ? e : 1e9;  // from the zone's centre, or the nearest spot
    for (const auto& sp : task.spots) err = std::min(err, std::hypot(q.x - sp.x, q.y - sp.y));
    r.placement_err_m = std::max(r.placement_err_m, err);
    if (p.place == sim::PalletPlace::kStacked) ++r.stacked;
  }
  if (explores(task)) {
    r.home_err_m = distance(in.robot, world.start);
    ok = ok && all_near && r.delivered == static_cast<int>(in.pallets.size()) &&
         r.stacked >= (task.stack >= 2 ? 1 : 0) && r.home_err_m <= in.success_radius &&
         r.drops == 0;
  } else {
    ok = ok && r.delivered >= 1 && r.placement_err_m <= 0.15 && r.drops == 0;
  }
  if (done && !ok && r.failure.empty())
    r.failure = r.collisions ? "collision"
                : r.drops
                    ? "pallet dropped"
                    : fmt::format(
                          "{} of {} pallets within 0.15 m of the zone's centre ({} in the zone), "
                          "{} stacked, {} pushes{}",
                          r.near, in.pallets.size(), r.delivered, r.stacked, r.pushes,
                          explores(task) ? fmt::format(", home error {:.3f} m", r.home_err_m) : "");
  return ok;
}

// Task 3: home, and coverage >= 98% of the reachable free space in SLAM's map.
bool judge_explore(const sim::World& world, const JudgeInputs& in, bool done, bool ok,
                   TaskReport& r) {
  r.home_err_m = distance(in.robot, world.start);
  if (in.slam_map)
    r.unexplored = planning::unexplored_cells(world.map, world.start, *in.slam_map,
                                              in.coverage_robot_radius);
  r.coverage = r.unexplored.coverage();
  ok = ok && r.home_err_m <= in.success_radius && r.coverage >= in.min_coverage;
  if (done && !ok && r.failure.empty())
    r.failure = r.collisions                         ? "collision"
                : r.home_err_m > in.success_radius ? fmt::format("home error {:.3f} m",
                                                                 r.home_err_m)
                                                   : fmt::format("coverage {:.1f}% < {:.0f}%",
                                                                 100 * r.coverage,
                                                                 100 * in.min_coverage);
  return ok;
}

}  // namespace

void judge_task(const TaskSpec& task, const sim::World& world, const TaskMachine& machine,
                const JudgeInputs& in, TaskReport& r) {
  r.time_s = in.time_s;
  r.collisions = in.collisions;
  r.pushes = in.pushes;
  r.drops = in.drops;
  r.waypoint_err_m = in.waypoint_err_m;
  r.final_state = mission_state_name(machine.state());
  r.log = machine.log();
  r.log.insert(r.log.end(), in.events.begin(), in.events.end());
  r.seen = machine.pallets();
  if (explores(task)) {  // the robot's frame is its start's: the pictures are the world's
    for (auto& k : r.seen) k.pose = compose(world.start, k.pose);
    for (auto& plan : r.plans)
      for (auto& q : plan) q = compose(world.start, q);
  }
  r.true_pallets.clear();
  for (const auto& p : in.pallets) r.true_pallets.push_back(p.spec);
  const bool done = machine.state() == MissionState::kDone;
  r.failure = machine.failure();
  if (!done && r.failure.empty())
    r.failure = fmt::format("not finished in {:.0f} s ({})", task.time_limit_s, r.final_state);
  bool ok = done && r.collisions == 0;
  if (task.kind == TaskKind::kNavigate) {
    r.home_err_m = distance(in.robot, world.start);
    ok = ok && r.home_err_m <= in.success_radius &&
         in.waypoint_err_m.size() == task.waypoints.size();
    for (double e : in.waypoint_err_m) ok = ok && e <= in.success_radius;
    if (done && !ok && r.failure.empty())
      r.failure = r.collisions ? "collision" : "a waypoint or home missed by more than the radius";
  } else if (task.kind == TaskKind::kExplore) {
    ok = judge_explore(world, in, done, ok, r);
  } else {
    ok = judge_pallets(task, world, in, done, ok, r);
  }
  r.success = ok;
  if (ok) r.failure.clear();
}

void save_task_png(const TaskSpec& task, const sim::World& world, const TaskReport& r,
                   const std::string& path) {
  Plot p(fmt::format("task {} '{}' on '{}' (seed {}): {}", r.task_number, r.task, world.name,
                     r.seed, r.success ? "success" : "FAILED: " + r.failure),
         "x [m]", "y [m]");
  p.background(r.map.width > 0 ? r.map : world.map);
  auto pts = [](const std::vector<Pose2>& v, Color c, const std::string& label, bool lines) {
    Series s;
    for (const auto& q : v) s.x.push_back(q.x), s.y.push_back(q.y);
    s.color = c, s.label = label, s.lines = lines, s.markers = !lines;
    return s;
  };
  for (size_t i = 0; i < r.plans.size(); ++i) {
    auto s = pts(r.plans[i], colors::kGray, i == 0 ? "plans" : "", true);
    s.dashed = true, s.thickness = 1;
    p.add(std::move(s));
  }
  p.add(pts(r.truth, colors::kBlue, "robot (true)", true));
  planning::add_unexplored(p, r.unexplored);
  for (const auto& z : world.zones) {
    const double x0 = z.cx - z.w / 2, x1 = z.cx + z.w / 2, y0 = z.cy - z.h / 2, y1 = z.cy + z.h / 2;
    p.add_line({x0, x1, x1, x0, x0}, {y0, y0, y1, y1, y0}, colors::kGreen, "zone " + z.name);
  }
  std::vector<Pose2> seen, truth;
  for (const auto& k : r.seen) seen.push_back(k.pose);
  for (const auto& t : r.true_pallets) truth.push_back(t.pose);
  if (!truth.empty()) p.add(pts(truth, colors::kOrange, "pallets (true, end)", false));
  if (!seen.empty()) p.add(pts(seen, colors::kRed, "pallets (seen)", false));
  if (!task.waypoints.empty()) p.add(pts(task.waypoints, colors::kPurple, "waypoints", false));
  p.save(path, 900, 800);
}

void write_task_outputs(const TaskSpec& task, const sim::World& world, const TaskReport& r,
                        const std::string& out_dir, const std::string& what_else) {
  std::filesystem::create_directories(out_dir);
  std::ofstream(out_dir + "/report.json") << json_text(report_json(r)) << "\n";
  save_task_png(task, world, r, out_dir + "/map.png");
  std::ofstream log(out_dir + "/status.log");
  for (const auto& l : r.log) log << l << "\n";
  fmt::print(
      "mission: {} in {:.1f} s of sim time{}{}{}\n  wrote {}/report.json, map.png, "
      "status.log\n",
      r.success ? "SUCCESS" : "FAILED", r.time_s, what_else,
      r.home_err_m >= 0 ? fmt::format(", home error {:.3f} m", r.home_err_m) : "",
      r.placement_err_m >= 0 ? fmt::format(", placement error {:.3f} m", r.placement_err_m) : "",
      out_dir);
  if (!r.success) fmt::print("  failure: {}\n", r.failure);
}

}  // namespace mbot::mission
