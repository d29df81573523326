// In-process SLAM evaluation.
#include "evals/slam_eval.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <opencv2/core.hpp>

#include "common/distance_transform.hpp"
#include "common/plot.hpp"
#include "evals/eval_common.hpp"
#include "evals/sim_robot.hpp"
#include "mbot_firmware/core/firmware.hpp"
#include "motion_controller/controller_settings.hpp"
#include "motion_controller/path_follower.hpp"
#include "sim/sim_settings.hpp"
#include "sim/simulator.hpp"
#include "slam/slam_settings.hpp"

namespace mbot::evals {

namespace {
/// Pose errors per scan, and the wall agreement: the share of SLAM occupied cells within 0.1 m of
/// a true wall (the SLAM map taken to the world frame through the start pose).
void score_slam_run(const sim::World& world, SlamRun& run) {
  const Pose2 start = world.start;
  double se = 0, sh = 0;
  for (size_t i = 0; i < run.truth.size(); ++i) {
    const double e = distance(run.truth[i], run.estimate[i]);
    const double h = std::abs(angle_diff(run.truth[i].theta, run.estimate[i].theta)) * 180 / kPi;
    se += e * e, sh += h * h;
    run.pos_max_m = std::max(run.pos_max_m, e);
    run.heading_max_deg = std::max(run.heading_max_deg, h);
  }
  const double n = std::max<size_t>(1, run.truth.size());
  run.pos_rms_m = std::sqrt(se / n);
  run.heading_rms_deg = std::sqrt(sh / n);
  // Wall agreement: share of SLAM occupied cells within 0.1 m of a true wall (SLAM map taken to
  // the world frame through the start pose).
  const auto& tm = world.map;
  std::vector<uint8_t> site(tm.cells.size());
  for (size_t i = 0; i < site.size(); ++i) site[i] = tm.cells[i] > 0;
  const auto d2 = squared_distance_transform(site, tm.width, tm.height);
  int occ = 0, good = 0;
  const auto& m = run.map;
  for (int cy = 0; cy < m.height; ++cy)
    for (int cx = 0; cx < m.width; ++cx) {
      if (m.at(cx, cy) <= 0) continue;
      ++occ;
      const Pose2 w = compose(start, Pose2{m.center_x(cx), m.center_y(cy), 0});
      const int tx = tm.cell_x(w.x), ty = tm.cell_y(w.y);
      if (!tm.in_bounds(tx, ty)) continue;
      if (std::sqrt(d2[static_cast<size_t>(ty) * tm.width + tx]) * tm.resolution <= 0.1 + 1e-9)
        ++good;
    }
  run.map_wall_agreement = occ ? static_cast<double>(good) / occ : 0;
}
}  // namespace

SlamRun run_slam_route(const sim::World& world, uint64_t seed, const sim::SimConfig& sim,
                       const slam::SlamOptions& opts, const control::FollowerOptions& ctrl,
                       double timeout_s) {
  SlamRun run;
  run.world = world.name;
  run.seed = seed;
  control::FollowerOptions fo = ctrl;
  fo.final_heading = false;  // the route's waypoints have no headings to turn to
  control::PathFollower follower(fo);
  SimRobotConfig rc;
  rc.sim = sim;
  rc.fw = sim_firmware_config();
  rc.ctrl = fo;
  rc.seed = seed;
  rc.slam = opts;
  SimRobot robot(world, rc);
  const Pose2 start = world.start;
  std::vector<Pose2> path;
  for (size_t i = 0; i < world.route.size(); ++i) {
    Pose2 p = relative(start, world.route[i]);
    const Pose2 next = i + 1 < world.route.size() ? relative(start, world.route[i + 1]) : p;
    p.theta = i + 1 < world.route.size() ? std::atan2(next.y - p.y, next.x - p.x) : 0.0;
    path.push_back(p);
  }
  std::vector<std::pair<int64_t, Pose2>> truth_hist;
  double spread_sum = 0;
  int spread_n = 0;
  bool path_sent = false;
  while (robot.now_us() * 1e-6 < timeout_s) {
    const int64_t now = robot.now_us();
    robot.sense();
    truth_hist.push_back({now, relative(start, robot.sim().true_pose())});
    if (now >= 2'000'000 && !path_sent) {
      follower.set_path(path);
      path_sent = true;
    }
    Pose2 pose;
    control::Command c;
    if (path_sent && robot.pose(pose)) c = follower.update(pose);
    if (auto u = robot.act(c)) {
      // truth at the scan's reference time
      Pose2 t = truth_hist.back().second;
      for (size_t k = truth_hist.size(); k-- > 1;) {
        if (truth_hist[k - 1].first <= u->utime && truth_hist[k].first >= u->utime) {
          t = interpolate(truth_hist[k - 1].second, truth_hist[k - 1].first, truth_hist[k].second,
                          truth_hist[k].first, u->utime);
          break;
        }
      }
      run.truth.push_back(t);
      run.estimate.push_back(u->pose);
      run.times_s.push_back(u->utime * 1e-6);
      if (u->processed) spread_sum += u->spread, ++spread_n;
      ++run.scans;
    }
    if (truth_hist.size() > 200) truth_hist.erase(truth_hist.begin(), truth_hist.begin() + 100);
    if (path_sent && follower.done()) {
      run.completed = true;
      break;
    }
  }
  run.duration_s = robot.now_us() * 1e-6;
  run.collisions = robot.sim().collisions();
  run.particle_spread_mean_m = spread_n ? spread_sum / spread_n : 0;
  run.map = robot.slam().map();
  score_slam_run(world, run);
  return run;
}

void save_slam_trace(const SlamRun& run, const std::string& path) {
  const auto dir = std::filesystem::path(path).parent_path();
  if (!dir.empty()) std::filesystem::create_directories(dir);
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + path);
  fmt::print(
      f, "scan,time_s,true_x,true_y,true_theta,est_x,est_y,est_theta,pos_err_m,heading_err_deg\n");
  for (size_t i = 0; i < run.truth.size(); ++i) {
    const auto& t = run.truth[i];
    const auto& e = run.estimate[i];
    fmt::print(f, "{},{:.3f},{:.4f},{:.4f},{:.5f},{:.4f},{:.4f},{:.5f},{:.4f},{:.3f}\n", i,
               i < run.times_s.size() ? run.times_s[i] : 0.0, t.x, t.y, t.theta, e.x, e.y, e.theta,
               distance(t, e), std::abs(angle_diff(t.theta, e.theta)) * 180 / kPi);
  }
  std::fclose(f);
}

void save_slam_overlay(const sim::World& world, const SlamRun& run, const std::string& path) {
  const Pose2 start = world.start;
  Plot p(fmt::format("SLAM in '{}' (seed {}): map and trajectories", world.name, run.seed), "x [m]",
         "y [m]");
  p.background(sim::start_frame_map_in_world(world, run.map));
  std::vector<double> tx, ty, ex, ey;
  for (size_t i = 0; i < run.truth.size(); ++i) {
    const Pose2 t = compose(start, run.truth[i]), e = compose(start, run.estimate[i]);
    tx.push_back(t.x), ty.push_back(t.y), ex.push_back(e.x), ey.push_back(e.y);
  }
  p.add_line(tx, ty, colors::kGreen, "true");
  p.add_line(ex, ey, colors::kBlue, "SLAM");
  p.save(path, 900, 900);
}

namespace {

using json = nlohmann::json;

struct SlamEvalArgs {
  std::vector<std::string> worlds;
  int seeds = 3;
  std::string json_path, png_dir = "out/eval", trace_dir;
  slam::SlamOptions slam;
  control::FollowerOptions ctrl;
  sim::SimConfig sim;
  EvalSettings cfg;
};

int run_slam_eval(const SlamEvalArgs& a) {
  const auto worlds =
      a.worlds.empty()
          ? std::vector<std::string>{std::string(MBOT_SOURCE_DIR) + "/sim/worlds/simple_room.toml",
                                     std::string(MBOT_SOURCE_DIR) + "/sim/worlds/default_maze.toml"}
          : a.worlds;
  const int seeds = a.seeds;
  const std::string& png_dir = a.png_dir;
  const std::string& trace_dir = a.trace_dir;
  json runs = json::array();
  bool ok = true;
  fmt::print("{:<14} {:>5} | {:>8} {:>8} {:>8} {:>8} | {:>8} {:>6} {:>5} {:>5}\n", "world", "seed",
             "pos_rms", "pos_max", "hd_rms", "hd_max", "spread", "walls", "coll", "done");
  for (const auto& wp : worlds) {
    const auto world = sim::load_world(wp);
    if (world.route.empty()) throw std::runtime_error(wp + ": the world has no route");
    for (int s = 1; s <= seeds; ++s) {
      const auto r = run_slam_route(world, static_cast<uint64_t>(s), a.sim, a.slam, a.ctrl);
      fmt::print("{:<14} {:>5} | {:8.4f} {:8.4f} {:8.3f} {:8.3f} | {:8.4f} {:6.3f} {:5d} {:>5}\n",
                 world.name, s, r.pos_rms_m, r.pos_max_m, r.heading_rms_deg, r.heading_max_deg,
                 r.particle_spread_mean_m, r.map_wall_agreement, r.collisions,
                 r.completed ? "yes" : "NO");
      runs.push_back(r);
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
  write_json({{"runs", runs}}, a.json_path);
  return verdict("slam", ok,
                 "all targets met (pos RMS <= 25 mm, max <= 60 mm, heading RMS <= 1.5 deg)");
}

}  // namespace

void add_slam_eval(CLI::App& app, EvalContext& ctx) {
  auto a = std::make_shared<SlamEvalArgs>();
  auto& s = a->cfg.settings;
  // the run's seed is each run's own; SLAM runs full, the controller's mode comes from a profile
  s.bind("slam", slam::slam_fields(a->slam).without_flag("seed").without_flag("mode").without_flag(
                     "global_localization"));
  s.bind("controller", control::controller_fields(a->ctrl).without_flag("mode"));
  s.bind("sim", sim::sim_fields(a->sim));
  a->cfg.default_profiles = {"slam/sim"};
  auto* sub = add_eval(app, ctx, "slam", "full SLAM in simulation along a world's fixed route", a,
                       run_slam_eval);
  sub->add_option("--world", a->worlds,
                  "world file(s); default: the simple and the maze evaluation worlds");
  sub->add_option("--seeds", a->seeds, "seeds per world")->check(CLI::Range(1, 1000));
  sub->add_option("--trace-dir", a->trace_dir,
                  "write per-scan truth, estimate and error as CSV (slam_<world>_<seed>.csv)");
}

}  // namespace mbot::evals
