// Task files (see task.hpp).
#include "mission/task.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "planning/astar.hpp"

namespace mbot::mission {

const char* task_kind_name(TaskKind k) {
  switch (k) {
    case TaskKind::kNavigate:
      return "navigate";
    case TaskKind::kDeliver:
      return "deliver";
    case TaskKind::kExplore:
      return "explore";
    case TaskKind::kWarehouse:
      return "warehouse";
  }
  return "?";
}

namespace {

std::vector<double> numbers(const toml::node* n, const std::string& what, size_t len,
                            const std::string& src) {
  const auto* arr = n ? n->as_array() : nullptr;
  if (!arr) throw TaskError(fmt::format("{}: '{}' must be an array of {} numbers", src, what, len));
  std::vector<double> out;
  for (const auto& e : *arr) {
    auto v = e.value<double>();
    if (!v || !std::isfinite(*v))
      throw TaskError(fmt::format("{}: '{}' must hold finite numbers", src, what));
    out.push_back(*v);
  }
  if (len && out.size() != len)
    throw TaskError(
        fmt::format("{}: '{}' must have {} numbers, has {}", src, what, len, out.size()));
  return out;
}

double number(const toml::table& t, const char* key, double dflt, double lo, double hi,
              const std::string& src) {
  const auto* n = t.get(key);
  if (!n) return dflt;
  auto v = n->value<double>();
  if (!v || !std::isfinite(*v) || *v < lo || *v > hi)
    throw TaskError(fmt::format("{}: '{}' must be a number in [{}, {}]", src, key, lo, hi));
  return *v;
}

void parse_waypoints(const toml::table& t, TaskSpec& s, const std::string& src) {
  const auto* arr = t["waypoints"].as_array();
  if (!arr) return;
  for (const auto& e : *arr) {
    const auto p = numbers(&e, "waypoints[]", 0, src);
    if (p.size() != 2 && p.size() != 3)
      throw TaskError(fmt::format("{}: each waypoint is [x, y] or [x, y, theta]", src));
    s.waypoints.push_back({p[0], p[1], p.size() == 3 ? p[2] : 0.0});
  }
}

void parse_pallets(const toml::table& t, TaskSpec& s, const std::string& src) {
  const auto* arr = t["pallets"].as_array();
  if (!arr) return;
  std::vector<sim::Pallet> out;
  for (const auto& e : *arr) {
    const auto* pt = e.as_table();
    if (!pt) throw TaskError(fmt::format("{}: [[pallets]] entries must be tables", src));
    const auto p = numbers((*pt)["pose"].node(), "pallets.pose", 3, src);
    sim::Pallet pl;
    // value_exact: toml++ 3.x converts a float to an integer with an unchecked cast (UB for 1e30)
    const int64_t id =
        (*pt)["id"].value_exact<int64_t>().value_or(static_cast<int64_t>(out.size()) + 1);
    if (id < 1 || id > 40) throw TaskError(fmt::format("{}: pallet id must be 1-40", src));
    pl.id = static_cast<int>(id);
    pl.pose = {p[0], p[1], p[2]};
    pl.default_tags();
    out.push_back(pl);
  }
  s.pallets = out;
}

TaskKind parse_kind(const toml::table& t, const std::string& src) {
  const auto k = t["task"].value_exact<int64_t>();
  if (!k || *k < 1 || *k > 4)
    throw TaskError(
        fmt::format("{}: 'task' must be 1 (navigate), 2 (deliver), 3 (explore) or 4 "
                    "(warehouse)",
                    src));
  return static_cast<TaskKind>(*k);
}

}  // namespace

TaskSpec parse_task(const std::string& text, const std::string& base_dir, const std::string& src) {
  toml::table t;
  try {
    t = toml::parse(text, src);
  } catch (const toml::parse_error& e) {
    throw TaskError(fmt::format("{}: {}", src, e.description()));
  }
  TaskSpec s;
  s.kind = parse_kind(t, src);
  s.name = t["name"].value_or(std::filesystem::path(src).stem().string());
  const std::string world = t["world"].value_or(std::string());
  s.world_path = (world.empty() || world == "default")
                     ? ""
                     : (std::filesystem::path(base_dir) / world).lexically_normal().string();
  const bool unknown = s.kind == TaskKind::kExplore || s.kind == TaskKind::kWarehouse;
  s.time_limit_s = number(t, "time_limit_s", unknown ? 900 : 180, 1, 1e6, src);
  s.start_known = t["start_known"].value_or(true);
  s.map_given = !unknown;
  s.zone = t["zone"].value_or(std::string("drop"));
  s.stack =
      static_cast<int>(number(t, "stack", s.kind == TaskKind::kWarehouse ? 2 : 0, 0, 10, src));
  s.pallet_count = static_cast<int>(
      number(t, "pallet_count", s.kind == TaskKind::kWarehouse ? 3 : 1, 1, 40, src));
  parse_waypoints(t, s, src);
  const double laps = number(t, "laps", 1, 1, 100000, src);
  if (laps != std::floor(laps))
    throw TaskError(fmt::format("{}: 'laps' must be a whole number", src));
  s.laps = static_cast<int>(laps);
  if (s.laps > 1) {
    if (s.kind != TaskKind::kNavigate)
      throw TaskError(fmt::format("{}: 'laps' is for task 1 (navigate)", src));
    if (s.waypoints.size() * s.laps > 100000 || s.time_limit_s * s.laps > 1e6)
      throw TaskError(fmt::format(
          "{}: laps x waypoints must be at most 100000 and laps x time_limit_s 1e6 s", src));
    const auto one = s.waypoints;
    for (int i = 1; i < s.laps; ++i) s.waypoints.insert(s.waypoints.end(), one.begin(), one.end());
    s.time_limit_s *= s.laps;
  }
  if (const auto* arr = t["spots"].as_array()) {
    for (const auto& e : *arr) {
      const auto p = numbers(&e, "spots[]", 3, src);
      s.spots.push_back({p[0], p[1], p[2] * kPi / 180});
    }
  }
  parse_pallets(t, s, src);
  if (const auto* st = t["start"].as_table()) {
    s.start_jitter_m = number(*st, "jitter_m", 0, 0, 10, src);
    s.start_jitter_rad = number(*st, "jitter_deg", 0, 0, 180, src) * kPi / 180;
  }
  if (const auto* pj = t["pallet_jitter"].as_table()) {
    s.pallet_jitter_m = number(*pj, "jitter_m", 0, 0, 10, src);
    s.pallet_jitter_rad = number(*pj, "jitter_deg", 0, 0, 180, src) * kPi / 180;
  }
  if (const auto* se = t["search"].as_table()) {
    const auto r = numbers((*se)["region"].node(), "search.region", 4, src);
    if (!(r[0] < r[2] && r[1] < r[3]))
      throw TaskError(
          fmt::format("{}: search.region is [x0, y0, x1, y1] with x0 < x1, y0 < y1", src));
    s.search = Region{r[0], r[1], r[2], r[3]};
    s.place_pallets_in_search = (*se)["place_pallets"].value_or(false);
  }
  if (s.kind == TaskKind::kNavigate && s.waypoints.empty())
    throw TaskError(fmt::format("{}: task 1 (navigate) needs 'waypoints'", src));
  if (s.kind == TaskKind::kDeliver && !s.search)
    throw TaskError(fmt::format("{}: task 2 (deliver) needs [search] region", src));
  if (s.kind == TaskKind::kWarehouse && s.spots.size() < 2)
    throw TaskError(
        fmt::format("{}: task 4 (warehouse) needs 'spots' ([x, y, heading_deg]: the "
                    "stack's, then the others')",
                    src));
  return s;
}

TaskSpec load_task(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw TaskError(fmt::format("{}: cannot read the task file", path));
  std::stringstream ss;
  ss << f.rdbuf();
  return parse_task(ss.str(), std::filesystem::path(path).parent_path().string(), path);
}

const sim::Zone& find_zone(const sim::World& w, const std::string& name) {
  for (const auto& z : w.zones)
    if (z.name == name) return z;
  throw TaskError(fmt::format("world '{}' has no zone '{}'", w.name, name));
}

namespace {

double clearance_at(const planning::CostGrid& c, double x, double y) {
  const int cx = static_cast<int>(std::floor((x - c.origin_x) / c.resolution));
  const int cy = static_cast<int>(std::floor((y - c.origin_y) / c.resolution));
  if (cx < 0 || cy < 0 || cx >= c.width || cy >= c.height) return 0.0;
  return c.distance[static_cast<size_t>(cy) * c.width + cx];
}

// A pallet pose a robot can pick from: clear of walls, an opening face with room to approach,
// away from the start, the zone and the other pallets.
bool pallet_fits(const planning::CostGrid& c, const sim::World& w, const sim::Pallet& p,
                 const sim::Zone& zone) {
  if (clearance_at(c, p.pose.x, p.pose.y) < 0.30) return false;
  if (std::hypot(p.pose.x - w.start.x, p.pose.y - w.start.y) < 0.8) return false;
  if (std::abs(p.pose.x - zone.cx) < zone.w / 2 + 0.4 &&
      std::abs(p.pose.y - zone.cy) < zone.h / 2 + 0.4)
    return false;
  for (const auto& q : w.pallets)
    if (q.id != p.id && std::hypot(p.pose.x - q.pose.x, p.pose.y - q.pose.y) < 0.6) return false;
  for (double sgn : {1.0, -1.0}) {
    const double d = p.size_x / 2 + 0.7;
    const double sx = p.pose.x + sgn * d * std::cos(p.pose.theta);
    const double sy = p.pose.y + sgn * d * std::sin(p.pose.theta);
    if (clearance_at(c, sx, sy) >= 0.25) return true;
  }
  return false;
}

}  // namespace

sim::World task_world(const TaskSpec& t, const sim::World& base, uint64_t seed) {
  sim::World w = base;
  if (t.pallets) w.pallets = *t.pallets;
  const bool needs_zone = t.kind == TaskKind::kDeliver || t.kind == TaskKind::kWarehouse;
  const sim::Zone zone = needs_zone ? find_zone(w, t.zone) : sim::Zone{};
  if (seed <= 1) return w;
  std::mt19937_64 rng(seed * 104729 + 17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  planning::DistanceGridOptions go;
  go.robot_radius = 0.0;
  go.unknown_is_obstacle = false;
  const planning::CostGrid c = planning::make_cost_grid(w.map, go);
  const Pose2 start0 = w.start;
  for (int k = 0; k < 1000 && (t.start_jitter_m > 0 || t.start_jitter_rad > 0); ++k) {
    const Pose2 s{start0.x + t.start_jitter_m * u(rng), start0.y + t.start_jitter_m * u(rng),
                  wrap_angle(start0.theta + t.start_jitter_rad * u(rng))};
    if (clearance_at(c, s.x, s.y) >= 0.25) {
      w.start = s;
      break;
    }
  }
  if (t.pallet_jitter_m > 0 || t.pallet_jitter_rad > 0) {
    for (auto& p : w.pallets) {  // each within the jitter where it still fits, else as written
      for (int k = 0; k < 1000; ++k) {
        sim::Pallet q = p;
        q.pose = {p.pose.x + t.pallet_jitter_m * u(rng), p.pose.y + t.pallet_jitter_m * u(rng),
                  wrap_angle(p.pose.theta + t.pallet_jitter_rad * u(rng))};
        if (pallet_fits(c, w, q, zone)) {
          p = q;
          break;
        }
      }
    }
  }
  if (!t.place_pallets_in_search || !t.search) return w;
  const Region& r = *t.search;
  std::uniform_real_distribution<double> ux(r.x0, r.x1), uy(r.y0, r.y1), ut(-kPi, kPi);
  for (auto& p : w.pallets) {
    bool placed = false;
    for (int k = 0; k < 5000 && !placed; ++k) {
      sim::Pallet q = p;
      q.pose = {ux(rng), uy(rng), ut(rng)};
      if (pallet_fits(c, w, q, zone)) p = q, placed = true;
    }
    if (!placed)
      throw TaskError(fmt::format("task '{}': no pallet pose in the search region fits", t.name));
  }
  return w;
}

sim::World load_task_world(const TaskSpec& t, uint64_t seed) {
  return task_world(t, sim::load_world_or_default(t.world_path), seed);
}

}  // namespace mbot::mission
