// mbot_eval: evaluations that print their figures, write JSON and PNGs, and exit non-zero when a
// target is missed.
//   square   1 m square, 4 loops, CW and CCW, at three speed limits (sim, lockstep)
//   step     body-velocity step responses (sim, lockstep)
//   odometry replay a real log's encoders + IMU through the firmware odometry (see odometry_eval)
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>

#include "common/plot.hpp"
#include "planning/movingai.hpp"
#include "slam/carmen.hpp"
#include "slam/slam_lcm.hpp"
#include "tools/eval_common.hpp"
#include "tools/explore_eval.hpp"
#include "tools/harness.hpp"
#include "tools/odometry_eval.hpp"
#include "tools/slam_eval.hpp"

using namespace mbot;
using namespace mbot::tools;
using json = nlohmann::json;

namespace {

void write_json(const json& j, const std::string& path) {
  if (path.empty()) return;
  if (auto dir = std::filesystem::path(path).parent_path(); !dir.empty())
    std::filesystem::create_directories(dir);
  std::ofstream(path) << j.dump(2) << "\n";
}

std::vector<Pose2> square_path(int loops, bool ccw) {
  std::vector<Pose2> p;
  const double s = ccw ? 1.0 : -1.0;
  const double h = kPi / 2;
  for (int i = 0; i < loops; ++i) {
    p.push_back({1, 0, s * h});
    p.push_back({1, s * 1, s * 2 * h});
    p.push_back({0, s * 1, -s * h});
    p.push_back({0, 0, 0});
  }
  return p;
}

json odo_json(const OdomErrors& e) {
  return {{"final_pos_err_m", e.final_pos_err_m},
          {"mean_pos_err_m", e.mean_pos_err_m},
          {"mean_heading_err_deg", e.mean_heading_err_deg}};
}

int run_square(const std::string& json_path, const std::string& png_dir, int loops, uint64_t seed,
               bool quick) {
  struct Speed {
    double v, w;
  };
  std::vector<Speed> speeds = {{0.1, kPi / 2}, {0.5, kPi}, {1.0, 2 * kPi}};
  if (quick) speeds = {{0.1, kPi / 2}};
  json runs = json::array();
  bool ok = true;
  std::vector<Plot> plots;
  std::string calib_src;
  default_calibration(&calib_src);
  fmt::print("square: {} loops per run, calibration: {}\n", loops, calib_src);
  fmt::print("{:>6} {:>6} {:>4} | {:>9} {:>9} {:>9} | {:>9} {:>9} {:>9} | {:>8} {:>4}\n", "v", "w",
             "dir", "enc_fin", "enc_mean", "enc_hdg", "fus_fin", "fus_mean", "fus_hdg", "track",
             "coll");
  for (const auto& sp : speeds) {
    for (bool ccw : {true, false}) {
      HarnessConfig cfg;
      cfg.fw = sim_firmware_config();
      cfg.ctrl.max_v = sp.v;
      cfg.ctrl.max_w = sp.w;
      cfg.seed = seed;
      Harness h(open_room(), cfg);
      for (int i = 0; i < 200; ++i) h.tick_command(0, 0);  // 2 s at rest: gyro bias estimate
      const auto path = square_path(loops, ccw);
      const auto samples = h.follow(path, 600.0);
      const auto enc = odometry_errors(samples, false), fus = odometry_errors(samples, true);
      // tracking: true pose distance to the commanded square
      std::vector<Pose2> poly = {{0, 0, 0}};
      for (int i = 0; i < 4; ++i) poly.push_back(path[i]);
      double se = 0;
      for (const auto& s : samples) {
        const double d = control::distance_to_path(poly, s.truth.x, s.truth.y);
        se += d * d;
      }
      const double rms = std::sqrt(se / std::max<size_t>(1, samples.size()));
      const int coll = h.simulator().collisions();
      const bool finished = !samples.empty() && samples.back().t < 599.0;
      fmt::print(
          "{:6.2f} {:6.2f} {:>4} | {:9.3f} {:9.3f} {:9.2f} | {:9.3f} {:9.3f} {:9.2f} | {:8.4f} "
          "{:4d}{}\n",
          sp.v, sp.w, ccw ? "ccw" : "cw", enc.final_pos_err_m, enc.mean_pos_err_m,
          enc.mean_heading_err_deg, fus.final_pos_err_m, fus.mean_pos_err_m,
          fus.mean_heading_err_deg, rms, coll, finished ? "" : "  (timed out)");
      runs.push_back({{"speed_mps", sp.v},
                      {"turn_radps", sp.w},
                      {"direction", ccw ? "ccw" : "cw"},
                      {"encoder_odometry", odo_json(enc)},
                      {"fused_odometry", odo_json(fus)},
                      {"tracking_rms_m", rms},
                      {"collisions", coll},
                      {"duration_s", samples.empty() ? 0.0 : samples.back().t},
                      {"completed", finished}});
      if (fus.mean_heading_err_deg * 3.0 > enc.mean_heading_err_deg) {
        fmt::print("  MISS: fused heading error not 3x below encoder-only\n");
        ok = false;
      }
      if (sp.v <= 0.1 + 1e-9 && rms > 0.03) {
        fmt::print("  MISS: tracking RMS {:.4f} m > 0.03 m at 0.1 m/s\n", rms);
        ok = false;
      }
      if (coll > 0 || !finished) ok = false;
      Plot p(fmt::format("{:.1f} m/s, {:.2f} rad/s, {}", sp.v, sp.w, ccw ? "CCW" : "CW"), "x [m]",
             "y [m]");
      std::vector<double> tx, ty, ex, ey, fx, fy;
      for (const auto& s : samples) {
        tx.push_back(s.truth.x), ty.push_back(s.truth.y);
        ex.push_back(s.encoder.x), ey.push_back(s.encoder.y);
        fx.push_back(s.fused.x), fy.push_back(s.fused.y);
      }
      std::vector<double> px, py;
      for (const auto& q : poly) px.push_back(q.x), py.push_back(q.y);
      p.add_line(px, py, colors::kGray, "target", true);
      p.add_line(tx, ty, colors::kBlack, "true");
      p.add_line(ex, ey, colors::kRed, "encoder odometry");
      p.add_line(fx, fy, colors::kBlue, "fused odometry");
      p.equal_aspect();
      plots.push_back(std::move(p));
    }
  }
  write_json({{"runs", runs}, {"loops", loops}, {"calibration", calib_src}}, json_path);
  if (!png_dir.empty()) {
    std::filesystem::create_directories(png_dir);
    save_grid(plots, 2, png_dir + "/square_paths.png");
    fmt::print("wrote {}/square_paths.png\n", png_dir);
  }
  fmt::print("square: {}\n", ok ? "all targets met" : "TARGETS MISSED");
  return ok ? 0 : 1;
}

int run_step(const std::string& json_path, const std::string& png_dir, uint64_t seed) {
  struct Step {
    const char* signal;
    double cmd;
  };
  const std::vector<Step> steps = {{"v", 0.1}, {"v", 0.4}, {"v", -0.1}, {"v", -0.4},
                                   {"w", 1.0}, {"w", 4.0}, {"w", -1.0}, {"w", -4.0}};
  json out = json::array();
  bool ok = true;
  std::vector<Plot> plots;
  fmt::print("{:>6} {:>8} | {:>8} {:>10} {:>10}\n", "signal", "command", "rise_s", "overshoot%",
             "settle_s");
  for (const auto& st : steps) {
    HarnessConfig cfg;
    cfg.fw = sim_firmware_config();
    cfg.seed = seed;
    Harness h(open_room(), cfg);
    std::vector<double> t, y, c;
    for (int i = 0; i < 30; ++i) h.tick_command(0, 0);
    const double t0 = h.time_s();
    const bool isv = std::string(st.signal) == "v";
    for (int i = 0; i < 150; ++i) {
      const auto s = h.tick_command(isv ? st.cmd : 0.0, isv ? 0.0 : st.cmd);
      t.push_back(s.t);
      y.push_back(isv ? s.v_true : s.w_ground);
      c.push_back(st.cmd);
    }
    const auto m = step_metrics(t, y, t0, st.cmd);
    const bool pass = m.settle_1pct_s <= 0.5 && m.overshoot_pct <= 5.0;
    ok = ok && pass;
    fmt::print("{:>6} {:8.2f} | {:8.3f} {:10.2f} {:10.3f} {}\n", st.signal, st.cmd, m.rise_s,
               m.overshoot_pct, m.settle_1pct_s, pass ? "" : " MISS");
    out.push_back({{"signal", st.signal},
                   {"command", st.cmd},
                   {"rise_s", m.rise_s},
                   {"overshoot_pct", m.overshoot_pct},
                   {"settle_1pct_s", m.settle_1pct_s}});
    std::vector<double> tt;
    for (double x : t) tt.push_back(x - t0);
    Plot p(fmt::format("step {} = {:.2f} {}", st.signal, st.cmd, isv ? "m/s" : "rad/s"), "t [s]",
           isv ? "v [m/s]" : "w [rad/s]");
    p.add_line(tt, c, colors::kGray, "command", true);
    p.add_line(tt, y, colors::kBlue, isv ? "true (wheels)" : "true (ground)");
    std::vector<double> hi(tt.size(), st.cmd * 1.01), lo(tt.size(), st.cmd * 0.99);
    p.add_line(tt, hi, colors::kGreen, "+-1%", true);
    p.add_line(tt, lo, colors::kGreen, "", true);
    plots.push_back(std::move(p));
  }
  write_json({{"steps", out}}, json_path);
  if (!png_dir.empty()) {
    std::filesystem::create_directories(png_dir);
    save_grid(plots, 4, png_dir + "/step_responses.png", 500, 380);
    fmt::print("wrote {}/step_responses.png\n", png_dir);
  }
  fmt::print("step: {}\n", ok ? "all targets met (settle <= 0.5 s within 1%, overshoot <= 5%)"
                              : "TARGETS MISSED");
  return ok ? 0 : 1;
}

int run_relations(const std::string& traj_path, const std::string& rel_path,
                  const std::string& json_path, double max_trans, double max_rot) {
  std::ifstream in(traj_path);
  if (!in) throw std::runtime_error(traj_path + ": cannot open trajectory");
  std::vector<slam::TimedPoseD> traj;
  std::string line;
  int bad = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    double t, x, y, th;
    if (!(ss >> t >> x >> y >> th) || !std::isfinite(t + x + y + th)) {
      ++bad;
      continue;
    }
    if (t > 1e12) t *= 1e-6;  // utime in microseconds
    traj.push_back({t, {x, y, th}});
  }
  if (traj.empty()) throw std::runtime_error(traj_path + ": no poses");
  const auto rf = slam::read_relations(rel_path);
  if (rf.relations.empty()) throw std::runtime_error(rel_path + ": no relations");
  const auto e = slam::evaluate_relations(traj, rf.relations);
  fmt::print(
      "relations: {} used, {} unmatched timestamps, {} bad relation lines, {} bad trajectory "
      "lines\n",
      e.used, e.unmatched, rf.bad_lines, bad);
  fmt::print(
      "  translational [m]:    mean {:.4f}  std {:.4f}  max {:.4f} | squared: mean {:.5f} std "
      "{:.5f} max {:.5f}\n",
      e.trans_mean, e.trans_std, e.trans_max, e.trans2_mean, e.trans2_std, e.trans2_max);
  fmt::print(
      "  rotational [deg]:     mean {:.3f}  std {:.3f}  max {:.3f} | squared: mean {:.4f} std "
      "{:.4f} max {:.4f}\n",
      e.rot_mean_deg, e.rot_std_deg, e.rot_max_deg, e.rot2_mean, e.rot2_std, e.rot2_max);
  write_json({{"used", e.used},
              {"unmatched", e.unmatched},
              {"bad_relation_lines", rf.bad_lines},
              {"translational",
               {{"mean_m", e.trans_mean},
                {"std_m", e.trans_std},
                {"max_m", e.trans_max},
                {"squared_mean", e.trans2_mean},
                {"squared_std", e.trans2_std},
                {"squared_max", e.trans2_max}}},
              {"rotational",
               {{"mean_deg", e.rot_mean_deg},
                {"std_deg", e.rot_std_deg},
                {"max_deg", e.rot_max_deg},
                {"squared_mean", e.rot2_mean},
                {"squared_std", e.rot2_std},
                {"squared_max", e.rot2_max}}}},
             json_path);
  if (e.used == 0) return 1;
  const bool ok =
      (max_trans <= 0 || e.trans_mean <= max_trans) && (max_rot <= 0 || e.rot_mean_deg <= max_rot);
  fmt::print("relations: {}\n", ok ? "within the targets" : "TARGET MISSED");
  return ok ? 0 : 1;
}

int run_slam_eval(const std::vector<std::string>& worlds, int seeds, const std::string& json_path,
                  const std::string& png_dir, const std::string& trace_dir,
                  const slam::SlamOptions& base) {
  json runs = json::array();
  bool ok = true;
  fmt::print("{:<14} {:>5} | {:>8} {:>8} {:>8} {:>8} | {:>8} {:>6} {:>5} {:>5}\n", "world", "seed",
             "pos_rms", "pos_max", "hd_rms", "hd_max", "spread", "walls", "coll", "done");
  for (const auto& wp : worlds) {
    const auto world = sim::load_world(wp);
    if (world.route.empty()) throw std::runtime_error(wp + ": the world has no route");
    for (int s = 1; s <= seeds; ++s) {
      const auto r = run_slam_route(world, static_cast<uint64_t>(s), base);
      fmt::print("{:<14} {:>5} | {:8.4f} {:8.4f} {:8.3f} {:8.3f} | {:8.4f} {:6.3f} {:5d} {:>5}\n",
                 world.name, s, r.pos_rms_m, r.pos_max_m, r.heading_rms_deg, r.heading_max_deg,
                 r.particle_spread_mean_m, r.map_wall_agreement, r.collisions,
                 r.completed ? "yes" : "NO");
      runs.push_back({{"world", world.name},
                      {"seed", s},
                      {"pos_rms_m", r.pos_rms_m},
                      {"pos_max_m", r.pos_max_m},
                      {"heading_rms_deg", r.heading_rms_deg},
                      {"heading_max_deg", r.heading_max_deg},
                      {"particle_spread_mean_m", r.particle_spread_mean_m},
                      {"map_wall_agreement", r.map_wall_agreement},
                      {"collisions", r.collisions},
                      {"completed", r.completed},
                      {"scans", r.scans}});
      const bool pass =
          r.completed && r.pos_rms_m <= 0.025 && r.pos_max_m <= 0.060 && r.heading_rms_deg <= 1.5;
      ok = ok && pass;
      if (!png_dir.empty() && s == 1) {
        std::filesystem::create_directories(png_dir);
        save_slam_overlay(world, r, png_dir + "/slam_" + world.name + ".png");
      }
      if (!trace_dir.empty())
        save_slam_trace(r, fmt::format("{}/slam_{}_{}.csv", trace_dir, world.name, s));
    }
  }
  write_json({{"runs", runs}}, json_path);
  fmt::print("slam: {}\n",
             ok ? "all targets met (pos RMS <= 25 mm, max <= 60 mm, heading RMS <= 1.5 deg)"
                : "TARGETS MISSED");
  return ok ? 0 : 1;
}

int run_movingai(const std::vector<std::string>& maps, const std::vector<std::string>& scens,
                 const std::string& json_path) {
  if (maps.size() != scens.size()) throw std::invalid_argument("give one --scen per --map");
  json per = json::array();
  int64_t problems = 0, mismatches = 0, expansions = 0;
  double total_us = 0;
  for (size_t m = 0; m < maps.size(); ++m) {
    const auto grid = planning::read_movingai_map(maps[m]);
    const auto sf = planning::read_movingai_scen(scens[m]);
    if (sf.items.empty()) throw std::runtime_error(scens[m] + ": no scenarios");
    planning::AStar astar;
    int64_t mm = 0, ex = 0;
    double us = 0;
    for (const auto& s : sf.items) {
      const auto t0 = std::chrono::steady_clock::now();
      const auto r = astar.plan(grid, s.sx, s.sy, s.gx, s.gy);
      us +=
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
      ex += r.expansions;
      const double len = r.found ? r.length : -1;
      if (!r.found || std::abs(len - s.optimal) > 1e-5 * std::max(1.0, s.optimal)) {
        if (mm < 3)
          fmt::print("  mismatch {}: ({},{})->({},{}) optimal {} got {} {}\n", maps[m], s.sx, s.sy,
                     s.gx, s.gy, s.optimal, len, r.reason);
        ++mm;
      }
    }
    const double n = static_cast<double>(sf.items.size());
    fmt::print(
        "{:<40} {:>6} problems {:>4} mismatches  {:8.1f} us/search  {:6.1f} ns/expansion  ({} bad "
        "lines)\n",
        std::filesystem::path(maps[m]).filename().string(), sf.items.size(), mm, us / n,
        us * 1000.0 / std::max<int64_t>(1, ex), sf.bad_lines);
    per.push_back({{"map", std::filesystem::path(maps[m]).filename().string()},
                   {"problems", sf.items.size()},
                   {"mismatches", mm},
                   {"mean_search_us", us / n},
                   {"ns_per_expansion", us * 1000.0 / std::max<int64_t>(1, ex)}});
    problems += static_cast<int64_t>(sf.items.size());
    mismatches += mm;
    expansions += ex;
    total_us += us;
  }
  write_json({{"problems", problems},
              {"mismatches", mismatches},
              {"mean_search_us", total_us / std::max<int64_t>(1, problems)},
              {"ns_per_expansion", total_us * 1000.0 / std::max<int64_t>(1, expansions)},
              {"maps", per}},
             json_path);
  fmt::print("movingai: {} problems, {} mismatches\n", problems, mismatches);
  return mismatches == 0 ? 0 : 1;
}

double peak_rss_mb() {
  std::ifstream st("/proc/self/status");
  std::string line;
  while (std::getline(st, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return 0;
}

int run_astar(std::vector<std::pair<std::string, std::string>> tests, const std::string& json_path,
              bool unknown_obstacle, double radius) {
  json out = json::array();
  bool ok = true;
  fmt::print("{:<10} {:>6} {:>8} {:>12} {:>12} {:>9} {:>9} {:>8}\n", "test", "passed", "queries",
             "min_clear_m", "wide_clear_m", "mean_ms", "max_ms", "mem_mb");
  for (const auto& [map_path, poses_path] : tests) {
    const auto grid = read_map(map_path);
    planning::DistanceGridOptions dopt;
    dopt.unknown_is_obstacle = unknown_obstacle;
    dopt.robot_radius = radius;
    const auto cg = planning::make_cost_grid(grid, dopt);
    std::ifstream in(poses_path);
    if (!in) throw std::runtime_error(poses_path + ": cannot open poses file");
    int n = 0;
    if (!(in >> n) || n < 0 || n > 100000)
      throw std::runtime_error(poses_path + ": bad count on the first line");
    planning::AStar astar;
    planning::AStarOptions ao;
    ao.proximity_weight = 5.0;
    ao.band = radius + 0.15;
    ao.exponent = 2.0;
    bool passed = true;
    double min_clear = 1e9, wide_clear = 1e9, sum_ms = 0, max_ms = 0;
    const double want = radius + 0.05;  // the target: robot radius + 5 cm where there is room
    int q = 0;
    for (int i = 0; i < n; ++i) {
      double sx, sy, gx, gy;
      int should;
      if (!(in >> sx >> sy >> gx >> gy >> should))
        throw std::runtime_error(fmt::format("{}: malformed line {}", poses_path, i + 2));
      // Poses given in decimal meters often sit exactly on a cell boundary (-7.45 on a grid from
      // -7.5 at 0.05): a tiny epsilon keeps 0.99999... from flooring into the neighbouring cell.
      auto cx = [&](double x) {
        return static_cast<int>(std::floor((x - grid.origin_x) / grid.resolution + 1e-6));
      };
      auto cy = [&](double y) {
        return static_cast<int>(std::floor((y - grid.origin_y) / grid.resolution + 1e-6));
      };
      const auto t0 = std::chrono::steady_clock::now();
      const auto r = astar.plan(cg, cx(sx), cy(sy), cx(gx), cy(gy), ao);
      std::vector<Pose2> path;
      if (r.found) path = planning::simplify_path(cg, r.cells, radius + 0.05);
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      ++q;
      sum_ms += ms;
      max_ms = std::max(max_ms, ms);
      bool good = r.found == static_cast<bool>(should);
      if (r.found) {
        good = good && r.cells.back() == std::make_pair(cx(gx), cy(gy));
        const double c = planning::path_clearance(cg, path);
        min_clear = std::min(min_clear, c);
        good = good && c + 1e-9 >= radius;  // every segment, not only the waypoints
        // where the corridor is wide enough, robot radius + 5 cm (less half a cell: the grid)
        const double wc = planning::wide_corridor_clearance(cg, path, want);
        wide_clear = std::min(wide_clear, wc);
        if (wc + 1e-9 < want - 0.5 * grid.resolution) {
          fmt::print(
              "  {} query {}: clearance {:.3f} m in a corridor wide enough for {:.2f}; path:",
              map_path, i, wc, want);
          for (const auto& p : path) fmt::print(" ({:.3f}, {:.3f})", p.x, p.y);
          fmt::print("\n");
          good = false;
        }
      }
      if (!good)
        fmt::print("  {} query {}: expected {} got {} ({})\n", map_path, i,
                   should ? "a path" : "no path", r.found ? "a path" : "no path", r.reason);
      passed = passed && good;
    }
    const std::string name = std::filesystem::path(map_path).stem().string();
    // the planner's own memory (the process's resident set, libraries included, is printed too)
    const double mem = astar.memory_bytes() / 1048576.0 + (cg.blocked.size() * 5) / 1048576.0;
    const double rss = peak_rss_mb();
    fmt::print(
        "{:<10} {:>6} {:>8} {:>12.3f} {:>12.3f} {:>9.3f} {:>9.3f} {:>8.1f}  "
        "(process peak RSS {:.0f} MB)\n",
        name, passed ? "yes" : "NO", q, min_clear > 1e8 ? 0.0 : min_clear,
        wide_clear > 1e8 ? 0.0 : wide_clear, q ? sum_ms / q : 0.0, max_ms, mem, rss);
    out.push_back({{"name", name},
                   {"passed", passed},
                   {"queries", q},
                   {"min_clearance_m", min_clear > 1e8 ? nullptr : json(min_clear)},
                   {"min_clearance_wide_m", wide_clear > 1e8 ? nullptr : json(wide_clear)},
                   {"mean_ms", q ? sum_ms / q : 0.0},
                   {"max_ms", max_ms},
                   {"peak_mem_mb", mem},
                   {"process_peak_rss_mb", rss}});
    ok = ok && passed;
  }
  write_json({{"tests", out}}, json_path);
  fmt::print("astar: {}\n", ok ? "all tests passed" : "TESTS FAILED");
  return ok ? 0 : 1;
}

int run_explore(const std::vector<std::string>& worlds, int seeds, int first_seed, int jobs,
                const tools::ExploreSettings& settings, const std::string& json_path,
                const std::string& png_dir) {
  settings.slam.validate();  // before the worker threads, which would not report it
  json runs = json::array();
  int ok_runs = 0, total = 0;
  bool ok = true;
  std::vector<sim::World> ws;
  for (const auto& wp : worlds) ws.push_back(sim::load_world_or_default(wp));
  // every (world, seed) run is independent: run them on `jobs` threads, print in order
  std::vector<std::pair<size_t, int>> tasks;
  for (size_t w = 0; w < ws.size(); ++w)
    for (int s = first_seed; s < first_seed + seeds; ++s) tasks.push_back({w, s});
  std::vector<std::optional<ExploreRun>> results(tasks.size());
  std::atomic<size_t> next{0};
  std::mutex mu;
  auto worker = [&]() {
    for (size_t i; (i = next++) < tasks.size();) {
      auto r =
          run_exploration(ws[tasks[i].first], static_cast<uint64_t>(tasks[i].second), settings);
      std::lock_guard<std::mutex> lk(mu);
      fmt::print(stderr, "explore: {} seed {} done: {} ({:.0f} s)\n", ws[tasks[i].first].name,
                 tasks[i].second, r.success ? "success" : "FAILED", r.time_s);
      results[i] = std::move(r);
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < std::max(1, jobs); ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  fmt::print("{:<16} {:>4} {:>7} {:>9} {:>8} {:>8} {:>9} {:>4} {:>8} {:>8}  {}\n", "world", "seed",
             "success", "home_err", "coverage", "time_s", "distance", "coll", "slam_rms",
             "slam_max", "state");
  for (size_t w = 0; w < ws.size(); ++w) {
    const auto& world = ws[w];
    int wok = 0;
    for (size_t i = 0; i < tasks.size(); ++i) {
      if (tasks[i].first != w) continue;
      const int s = tasks[i].second;
      const auto& r = *results[i];
      fmt::print(
          "{:<16} {:>4} {:>7} {:9.3f} {:8.3f} {:8.1f} {:9.1f} {:>4} {:8.3f} {:8.3f}  {} {}\n",
          world.name, s, r.success ? "yes" : "NO", r.home_err_m, r.coverage, r.time_s, r.distance_m,
          r.collisions, r.slam_err_rms_m, r.slam_err_max_m, r.final_state, r.message);
      runs.push_back({{"world", world.name},
                      {"seed", s},
                      {"success", r.success},
                      {"home_err_m", r.home_err_m},
                      {"coverage", r.coverage},
                      {"time_s", r.time_s},
                      {"distance_m", r.distance_m},
                      {"collisions", r.collisions},
                      {"slam_err_rms_m", r.slam_err_rms_m},
                      {"slam_err_max_m", r.slam_err_max_m},
                      {"state", r.final_state}});
      wok += r.success;
      ok = ok && r.collisions == 0 && (!r.success || (r.home_err_m <= 0.05 && r.coverage >= 0.98));
      if (!png_dir.empty() && s == first_seed) {
        std::filesystem::create_directories(png_dir);
        save_explore_png(world, r, png_dir + "/explore_" + world.name + ".png");
      }
    }
    ok = ok && wok >= 0.95 * seeds;
    ok_runs += wok;
    total += seeds;
  }
  const double rate = total ? static_cast<double>(ok_runs) / total : 0;
  write_json({{"runs", runs}, {"success_rate", rate}}, json_path);
  fmt::print("explore: success rate {:.0f}% ({}/{}); {}\n", 100 * rate, ok_runs, total,
             ok ? "targets met" : "TARGETS MISSED");
  return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mbot evaluations"};
  app.require_subcommand(1);
  std::string json_path, png_dir = "out/eval";
  uint64_t seed = 1;
  int loops = 4;
  bool quick = false;
  auto* sq = app.add_subcommand("square", "1 m square, CW and CCW, three speed limits");
  sq->add_option("--json", json_path, "write results as JSON");
  sq->add_option("--png-dir", png_dir, "directory for PNGs");
  sq->add_option("--loops", loops, "loops per run")->check(CLI::Range(1, 100));
  sq->add_option("--seed", seed, "simulator seed");
  sq->add_flag("--quick", quick, "only the slow speed (for ctest)");
  auto* stp = app.add_subcommand("step", "body-velocity step responses");
  stp->add_option("--json", json_path, "write results as JSON");
  stp->add_option("--png-dir", png_dir, "directory for PNGs");
  stp->add_option("--seed", seed, "simulator seed");
  std::string log;
  auto* od = app.add_subcommand("odometry",
                                "replay a real log's encoders+IMU through the firmware odometry");
  od->add_option("--log", log, "LCM log with MBOT_ENCODERS, MBOT_IMU, TRUE_POSE")->required();
  od->add_option("--json", json_path, "write results as JSON");
  od->add_option("--png-dir", png_dir, "directory for PNGs");
  std::string traj, rel;
  double max_trans = 0.030, max_rot = 0.8;
  auto* re =
      app.add_subcommand("relations", "Kuemmerle et al. 2009 relative-pose error of a trajectory");
  re->add_option("--traj", traj, "trajectory.txt (timestamp x y theta)")->required();
  re->add_option("--relations", rel, ".relations file")->required();
  re->add_option("--json", json_path, "write results as JSON");
  re->add_option("--max-trans", max_trans, "target mean translational error (m); 0 = none");
  re->add_option("--max-rot", max_rot, "target mean rotational error (deg); 0 = none");
  std::vector<std::string> worlds;
  int seeds = 3;
  auto* se = app.add_subcommand("slam", "full SLAM in simulation along a world's fixed route");
  se->add_option("--world", worlds,
                 "world file(s); default: the simple and the maze evaluation worlds");
  se->add_option("--seeds", seeds, "seeds per world")->check(CLI::Range(1, 1000));
  auto slam_base = default_sim_slam_options();
  se->add_option("--particles", slam_base.pf.particles, "particle count")
      ->check(CLI::Range(1, 100000));
  se->add_option("--json", json_path, "write results as JSON");
  se->add_option("--png-dir", png_dir, "directory for PNGs");
  slam::add_slam_model_options(*se, slam_base);
  std::string trace_dir;
  se->add_option("--trace-dir", trace_dir,
                 "write per-scan truth, estimate and error as CSV (slam_<world>_<seed>.csv)");
  std::vector<std::string> mai_maps, mai_scens;
  auto* mai = app.add_subcommand("movingai", "pure octile A* on Moving AI benchmarks");
  mai->add_option("--map", mai_maps,
                  "Moving AI .map (repeatable); default: all in ../shared/data/movingai");
  mai->add_option("--scen", mai_scens, ".scen for each --map");
  mai->add_option("--json", json_path, "write results as JSON");
  std::string as_map, as_poses;
  bool unknown_free = false;
  double radius = 0.1;
  auto* ast = app.add_subcommand(
      "astar", "the course's A* tests (path exists exactly when expected, clearance, timing)");
  ast->add_option("--map", as_map, "a map (with --poses) instead of the course tests");
  ast->add_option("--poses", as_poses, "poses file: N, then 'sx sy gx gy should_exist' lines");
  ast->add_option("--robot-radius", radius, "m")->check(CLI::PositiveNumber);
  ast->add_flag("--unknown-free", unknown_free, "treat unknown cells as free");
  ast->add_option("--json", json_path, "write results as JSON");
  std::vector<std::string> ex_worlds;
  int ex_seeds = 20;
  auto* exs =
      app.add_subcommand("explore", "explore a world until no frontier is left, then return home");
  exs->add_option("--world", ex_worlds, "world file(s); default: the shipped exploration worlds");
  exs->add_option("--seeds", ex_seeds, "seeds per world")->check(CLI::Range(1, 1000));
  int ex_first = 1, ex_jobs = 1;
  exs->add_option("--first-seed", ex_first, "seeds run from here")->check(CLI::Range(1, 1000000));
  exs->add_option("--jobs", ex_jobs, "runs in parallel (threads)")->check(CLI::Range(1, 64));
  tools::ExploreSettings ex_set;
  exs->add_option("--home-tolerance", ex_set.exploration.home_tolerance,
                  "m: home reached, on the SLAM pose")
      ->check(CLI::Range(0.001, 1.0));
  exs->add_option("--robot-radius", ex_set.exploration.robot_radius,
                  "m: planning radius of the exploration")
      ->check(CLI::Range(0.05, 0.5));
  exs->add_option("--max-v", ex_set.max_v, "m/s: path follower speed cap")
      ->check(CLI::Range(0.05, 1.0));
  exs->add_option("--max-w", ex_set.max_w, "rad/s: path follower turn rate cap")
      ->check(CLI::Range(0.1, 6.0));
  exs->add_option("--particles", ex_set.slam.pf.particles, "SLAM particle count")
      ->check(CLI::Range(1, 100000));
  slam::add_slam_model_options(*exs, ex_set.slam);
  exs->add_option("--pos-tolerance", ex_set.pos_tolerance, "m: path follower waypoint tolerance")
      ->check(CLI::Range(0.001, 1.0));
  exs->add_option("--json", json_path, "write results as JSON");
  exs->add_option("--png-dir", png_dir, "directory for PNGs");
  CLI11_PARSE(app, argc, argv);
  if (*exs && ex_worlds.empty()) {
    ex_worlds = {std::string(MBOT_SOURCE_DIR) + "/sim/worlds/simple_room.toml", "default",
                 std::string(MBOT_SOURCE_DIR) + "/sim/worlds/course_sweep_exploration.toml"};
  }
  if (*mai && mai_maps.empty()) {
    for (const auto& e :
         std::filesystem::directory_iterator(std::string(MBOT_SHARED_DIR) + "/data/movingai"))
      if (e.path().extension() == ".map")
        mai_maps.push_back(e.path().string()), mai_scens.push_back(e.path().string() + ".scen");
    std::sort(mai_maps.begin(), mai_maps.end());
    std::sort(mai_scens.begin(), mai_scens.end());
  }
  if (worlds.empty()) {
    worlds = {std::string(MBOT_SOURCE_DIR) + "/sim/worlds/simple_room.toml",
              std::string(MBOT_SOURCE_DIR) + "/sim/worlds/default_maze.toml"};
  }
  try {
    if (*sq) return run_square(json_path, png_dir, loops, seed, quick);
    if (*stp) return run_step(json_path, png_dir, seed);
    if (*od) return run_odometry_eval(log, json_path, png_dir);
    if (*re) return run_relations(traj, rel, json_path, max_trans, max_rot);
    if (*se) return run_slam_eval(worlds, seeds, json_path, png_dir, trace_dir, slam_base);
    if (*mai) return run_movingai(mai_maps, mai_scens, json_path);
    if (*exs)
      return run_explore(ex_worlds, ex_seeds, ex_first, ex_jobs, ex_set, json_path, png_dir);
    if (*ast) {
      std::vector<std::pair<std::string, std::string>> tests;
      if (!as_map.empty()) {
        if (as_poses.empty()) throw std::invalid_argument("--map needs --poses");
        tests.push_back({as_map, as_poses});
      } else {
        for (const char* t : {"convex", "empty", "filled", "maze", "narrow", "wide"}) {
          const std::string d = std::string(MBOT_SHARED_DIR) + "/data/botlab/astar/";
          tests.push_back({d + t + ".map", d + t + "_poses.txt"});
        }
      }
      return run_astar(tests, json_path, !unknown_free, radius);
    }
  } catch (const std::exception& e) {
    std::cerr << "mbot_eval: error: " << e.what() << "\n";
    return 2;
  }
  return 2;
}
