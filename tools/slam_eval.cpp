// In-process SLAM evaluation.
#include "tools/slam_eval.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <opencv2/core.hpp>

#include "common/distance_transform.hpp"
#include "common/plot.hpp"
#include "mbot_firmware/core/firmware.hpp"
#include "motion_controller/path_follower.hpp"
#include "sim/simulator.hpp"
#include "tools/eval_common.hpp"
#include "tools/slam_robot.hpp"

namespace mbot::tools {

slam::SlamOptions default_sim_slam_options() {
  slam::SlamOptions o;
  o.mode = slam::Mode::kFull;
  o.map_size_x = o.map_size_y = 24.0;
  o.map_origin_x = o.map_origin_y = -12.0;
  o.field_window = 12.0;
  // Measured on the evaluation worlds (docs/slam.md): a 2.5 cm grid halves the quantization of
  // wall positions that limits scan matching on 5 cm; a narrower likelihood field suits it.
  o.resolution = 0.025;
  o.field.sigma = 0.03;
  // The simulator's odometry (wheel encoders fused with the gyro, sim/simulator.hpp's noise) is
  // good to well under 1% of the distance driven: a tight motion prior keeps the matcher from
  // sliding along corridors (docs/slam.md: measured against looser ones).
  o.matcher.prior_xy = 0.002, o.matcher.prior_xy_per_m = 0.01;
  o.matcher.prior_theta = 0.002, o.matcher.prior_theta_per_rad = 0.02;
  return o;
}

SlamRun run_slam_route(const sim::World& world, uint64_t seed, const slam::SlamOptions& opts,
                       double max_v, double timeout_s) {
  SlamRun run;
  run.seed = seed;
  control::FollowerOptions fo;
  fo.max_v = max_v;
  fo.max_w = kPi / 2;
  fo.final_heading = false;
  control::PathFollower follower(fo);
  SlamRobot robot(world, seed, opts);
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
  run.particle_spread_mean_m = spread_n ? spread_sum / spread_n : 0;
  run.map = robot.slam().map();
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
  return run;
}

void save_slam_trace(const SlamRun& run, const std::string& path) {
  const auto dir = std::filesystem::path(path).parent_path();
  if (!dir.empty()) std::filesystem::create_directories(dir);
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + path);
  fmt::print(f, "scan,time_s,true_x,true_y,true_theta,est_x,est_y,est_theta,pos_err_m,heading_err_deg\n");
  for (size_t i = 0; i < run.truth.size(); ++i) {
    const auto& t = run.truth[i];
    const auto& e = run.estimate[i];
    fmt::print(f, "{},{:.3f},{:.4f},{:.4f},{:.5f},{:.4f},{:.4f},{:.5f},{:.4f},{:.3f}\n", i,
               i < run.times_s.size() ? run.times_s[i] : 0.0, t.x, t.y, t.theta, e.x, e.y, e.theta,
               distance(t, e), std::abs(angle_diff(t.theta, e.theta)) * 180 / kPi);
  }
  std::fclose(f);
}

OccupancyGrid slam_map_in_world(const sim::World& world, const OccupancyGrid& m) {
  OccupancyGrid g = world.map;
  const Pose2 inv = inverse(world.start);
  for (int cy = 0; cy < g.height; ++cy)
    for (int cx = 0; cx < g.width; ++cx) {
      const Pose2 s = compose(inv, Pose2{g.center_x(cx), g.center_y(cy), 0});
      const int mx = m.cell_x(s.x), my = m.cell_y(s.y);
      const int8_t v = m.in_bounds(mx, my) ? m.at(mx, my) : 0;
      g.at(cx, cy) = v > 0 ? 100 : (v < 0 ? -100 : 0);
    }
  return g;
}

void save_slam_overlay(const sim::World& world, const SlamRun& run, const std::string& path) {
  const Pose2 start = world.start;
  Plot p(fmt::format("SLAM in '{}' (seed {}): map and trajectories", world.name, run.seed), "x [m]",
         "y [m]");
  p.background(slam_map_in_world(world, run.map));
  std::vector<double> tx, ty, ex, ey;
  for (size_t i = 0; i < run.truth.size(); ++i) {
    const Pose2 t = compose(start, run.truth[i]), e = compose(start, run.estimate[i]);
    tx.push_back(t.x), ty.push_back(t.y), ex.push_back(e.x), ey.push_back(e.y);
  }
  p.add_line(tx, ty, colors::kGreen, "true");
  p.add_line(ex, ey, colors::kBlue, "SLAM");
  p.save(path, 900, 900);
}

}  // namespace mbot::tools
