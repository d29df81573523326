// eval astar: the course's A* tests (../shared/data/botlab/astar): a path exists exactly when
// expected, every segment keeps the robot radius, robot radius + 5 cm wherever the corridor is wide
// enough; timing and memory are printed.
#include <fmt/format.h>

#include <filesystem>
#include <fstream>

#include "common/occupancy_grid.hpp"
#include "evals/eval_common.hpp"
#include "planning/astar.hpp"
#include "planning/movingai.hpp"
#include "planning/planning_settings.hpp"

namespace mbot::evals {

namespace {

using json = nlohmann::json;

double peak_rss_mb() {
  std::ifstream st("/proc/self/status");
  std::string line;
  while (std::getline(st, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return 0;
}

struct TestStats {
  bool passed = true;
  int queries = 0;
  int snapped = 0;  ///< starts moved out of the robot radius's reach of a wall
  double min_clear = 1e9, wide_clear = 1e9, sum_ms = 0, max_ms = 0;
};

/// One query: plans, simplifies, checks it; prints what failed. True when it passed.
bool run_query(const OccupancyGrid& grid, const planning::CostGrid& cg, planning::AStar& astar,
               const planning::PlannerOptions& po, const double q[4], bool should,
               const std::string& where, const std::function<double()>& wall_s, TestStats& st) {
  const double radius = po.robot_radius, margin = po.clearance_margin;
  const planning::AStarOptions ao = po.astar();
  const double want = radius + 0.05;  // the target: robot radius + 5 cm where there is room
  // Poses given in decimal meters often sit exactly on a cell boundary (-7.45 on a grid from
  // -7.5 at 0.05): a tiny epsilon keeps 0.99999... from flooring into the neighbouring cell.
  auto cx = [&](double x) {
    return static_cast<int>(std::floor((x - grid.origin_x) / grid.resolution + 1e-6));
  };
  auto cy = [&](double y) {
    return static_cast<int>(std::floor((y - grid.origin_y) / grid.resolution + 1e-6));
  };
  const double t0 = wall_s();
  // As the planning server does: a start nearer a wall than the robot radius (the robot stands
  // where it stands) moves to the nearest free cell within start_snap.
  int sx = cx(q[0]), sy = cy(q[1]);
  const auto s = planning::nearest_free(
      cg, sx, sy, static_cast<int>(std::floor(po.start_snap / grid.resolution + 1e-9)));
  if (s.first >= 0 && s != std::make_pair(sx, sy)) {
    ++st.snapped;
    sx = s.first, sy = s.second;
  }
  const auto r = astar.plan(cg, sx, sy, cx(q[2]), cy(q[3]), ao);
  std::vector<Pose2> path;
  if (r.found) path = planning::simplify_path(cg, r.cells, radius + margin);
  const double ms = (wall_s() - t0) * 1e3;
  ++st.queries;
  st.sum_ms += ms;
  st.max_ms = std::max(st.max_ms, ms);
  bool good = r.found == should;
  if (r.found) {
    good = good && r.cells.back() == std::make_pair(cx(q[2]), cy(q[3]));
    const double c = planning::path_clearance(cg, path);
    st.min_clear = std::min(st.min_clear, c);
    good = good && c + 1e-9 >= radius;  // every segment, not only the waypoints
    // where the corridor is wide enough, robot radius + 5 cm (less half a cell: the grid)
    const double wc = planning::wide_corridor_clearance(cg, path, want);
    st.wide_clear = std::min(st.wide_clear, wc);
    if (wc + 1e-9 < want - 0.5 * grid.resolution) {
      fmt::print("  {}: clearance {:.3f} m in a corridor wide enough for {:.2f}; path:", where, wc,
                 want);
      for (const auto& p : path) fmt::print(" ({:.3f}, {:.3f})", p.x, p.y);
      fmt::print("\n");
      good = false;
    }
  }
  if (!good)
    fmt::print("  {}: expected {} got {} ({})\n", where, should ? "a path" : "no path",
               r.found ? "a path" : "no path", r.reason);
  return good;
}

/// One map and its poses file: every query, then the test's row and JSON.
bool run_test(const std::string& map_path, const std::string& poses_path,
              const planning::PlannerOptions& po, const std::function<double()>& wall_s,
              json& out) {
  const auto grid = read_map(map_path);
  const auto cg = planning::make_cost_grid(grid, po.grid());
  const auto queries = planning::read_course_poses(poses_path);
  planning::AStar astar;
  TestStats st;
  for (size_t i = 0; i < queries.size(); ++i) {
    const auto& c = queries[i];
    const double q[4] = {c.sx, c.sy, c.gx, c.gy};
    const bool good = run_query(grid, cg, astar, po, q, c.should_exist,
                                fmt::format("{} query {}", map_path, i), wall_s, st);
    st.passed = st.passed && good;
  }
  const std::string name = std::filesystem::path(map_path).stem().string();
  // the planner's own memory (the process's resident set, libraries included, is printed too)
  const double mem = astar.memory_bytes() / 1048576.0 + (cg.blocked.size() * 5) / 1048576.0;
  const double rss = peak_rss_mb();
  const int q = st.queries;
  fmt::print(
      "{:<10} {:>6} {:>8} {:>7} {:>12.3f} {:>12.3f} {:>9.3f} {:>9.3f} {:>8.1f}  "
      "(process peak RSS {:.0f} MB)\n",
      name, st.passed ? "yes" : "NO", q, st.snapped, st.min_clear > 1e8 ? 0.0 : st.min_clear,
      st.wide_clear > 1e8 ? 0.0 : st.wide_clear, q ? st.sum_ms / q : 0.0, st.max_ms, mem, rss);
  out.push_back({{"name", name},
                 {"passed", st.passed},
                 {"queries", q},
                 {"starts_snapped", st.snapped},
                 {"min_clearance_m", st.min_clear > 1e8 ? nullptr : json(st.min_clear)},
                 {"min_clearance_wide_m", st.wide_clear > 1e8 ? nullptr : json(st.wide_clear)},
                 {"mean_ms", q ? st.sum_ms / q : 0.0},
                 {"max_ms", st.max_ms},
                 {"peak_mem_mb", mem},
                 {"process_peak_rss_mb", rss}});
  return st.passed;
}

struct AstarArgs {
  std::string map, poses, json_path;
  planning::PlannerOptions planner;
  EvalSettings cfg;
  std::function<double()> wall_s;
};

int run_astar(const AstarArgs& a) {
  std::vector<std::pair<std::string, std::string>> tests;
  if (!a.map.empty()) {
    if (a.poses.empty()) throw std::invalid_argument("--map needs --poses");
    tests.push_back({a.map, a.poses});
  } else {
    for (const char* t : {"convex", "empty", "filled", "maze", "narrow", "wide"}) {
      const std::string d = std::string(MBOT_SHARED_DIR) + "/data/botlab/astar/";
      tests.push_back({d + t + ".map", d + t + "_poses.txt"});
    }
  }
  json out = json::array();
  bool ok = true;
  fmt::print("{:<10} {:>6} {:>8} {:>7} {:>12} {:>12} {:>9} {:>9} {:>8}\n", "test", "passed",
             "queries", "snapped", "min_clear_m", "wide_clear_m", "mean_ms", "max_ms", "mem_mb");
  for (const auto& [map_path, poses_path] : tests)
    ok = run_test(map_path, poses_path, a.planner, a.wall_s, out) && ok;
  write_json({{"tests", out}}, a.json_path);
  return verdict("astar", ok, "all tests passed");
}

}  // namespace

void add_astar_eval(CLI::App& app, EvalContext& ctx) {
  auto a = std::make_shared<AstarArgs>();
  a->wall_s = ctx.wall_s;
  // the planner's settings (--robot-radius, --unknown-free, ...); the course's robot by default
  a->cfg.settings.bind("planner", planning::planner_fields(a->planner));
  a->cfg.default_profiles = {"planner/course"};
  auto* sub = add_eval(app, ctx, "astar",
                       "the course's A* tests (path exists exactly when expected, clearance, "
                       "timing)",
                       a, run_astar);
  sub->add_option("--map", a->map, "a map (with --poses) instead of the course tests");
  sub->add_option("--poses", a->poses, "poses file: N, then 'sx sy gx gy should_exist' lines");
}

}  // namespace mbot::evals
