// In-process exploration evaluation.
#include "tools/explore_eval.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <deque>

#include "common/plot.hpp"
#include "motion_controller/path_follower.hpp"
#include "sim/simulator.hpp"
#include "tools/eval_common.hpp"
#include "tools/slam_eval.hpp"
#include "tools/slam_robot.hpp"

namespace mbot::tools {

double explore_coverage(const sim::World& world, const OccupancyGrid& slam_map) {
  // reachable free space of the true world (robot radius) known as free in the SLAM map
  planning::DistanceGridOptions dopt;
  dopt.robot_radius = 0.12;
  dopt.unknown_is_obstacle = true;
  const auto cg = planning::make_cost_grid(world.map, dopt);
  const auto& g = world.map;
  const Pose2 start = world.start;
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

slam::SlamOptions default_explore_slam_options() {
  auto o = default_sim_slam_options();
  o.freeze_after_scans = 8;
  o.home_relocalize_radius = 1.5;
  return o;
}

ExploreRun run_exploration(const sim::World& world, uint64_t seed, const ExploreSettings& st) {
  const double timeout_s = st.timeout_s;
  ExploreRun run;
  run.seed = seed;
  control::FollowerOptions fo;
  fo.max_v = st.max_v;
  fo.max_w = st.max_w;
  fo.final_heading = false;
  fo.pos_tolerance = st.pos_tolerance;
  control::PathFollower follower(fo);
  auto so = st.slam;
  so.map_size_x = so.map_size_y = 2 * std::max(world.map.size_x(), world.map.size_y()) + 2;
  so.map_origin_x = so.map_origin_y = -so.map_size_x / 2;
  SlamRobot robot(world, seed, so);
  planning::Exploration ex(st.exploration);
  const Pose2 start = world.start;
  Pose2 last_truth = start;
  double next_explore = 0.0;
  planning::ExplorationOutput eo;
  double err_sq = 0;
  int err_n = 0;
  while (robot.now_us() * 1e-6 < timeout_s) {
    const int64_t now = robot.now_us();
    robot.sense();
    Pose2 pose;
    const bool have = robot.pose(pose);
    if (have && now * 1e-6 >= next_explore && now > 1'000'000) {
      next_explore = now * 1e-6 + 0.5;
      const double err = distance(pose, relative(start, robot.sim().true_pose()));
      run.slam_err_max_m = std::max(run.slam_err_max_m, err);
      err_sq += err * err, ++err_n;
      eo = ex.update(robot.slam().map(), pose, now * 1e-6);
      if (eo.new_path) follower.set_path(eo.path);
      if (std::getenv("MBOT_EXPLORE_TRACE") && (eo.new_path || !eo.message.empty()))
        fmt::print(
            stderr,
            "t={:.1f} {} frontiers={} path={} pose=({:.2f}, {:.2f}) error={:.3f} target={} "
            "{}\n",
            now * 1e-6, planning::state_name(eo.state), eo.frontiers, eo.path.size(), pose.x,
            pose.y, err,
            eo.have_target ? fmt::format("({:.2f}, {:.2f})", eo.target_x, eo.target_y) : "none",
            eo.message);
      if (eo.state == planning::ExploreState::kCompleted ||
          eo.state == planning::ExploreState::kFailed)
        break;
    }
    control::Command c;
    if (have) c = follower.update(pose);
    robot.act(c);
    const Pose2 t = robot.sim().true_pose();
    if (robot.sim().collisions() > static_cast<int>(run.contacts.size())) {
      run.contacts.push_back(t);
      if (std::getenv("MBOT_EXPLORE_TRACE"))
        fmt::print(stderr, "t={:.1f} wall contact at ({:.2f}, {:.2f}, {:.2f})\n",
                   robot.now_us() * 1e-6, t.x, t.y, t.theta);
    }
    run.distance_m += distance(t, last_truth);
    last_truth = t;
    if (run.truth.empty() || distance(run.truth.back(), t) > 0.02) run.truth.push_back(t);
  }
  run.time_s = robot.now_us() * 1e-6;
  run.slam_err_rms_m = err_n ? std::sqrt(err_sq / err_n) : 0.0;
  if (std::getenv("MBOT_EXPLORE_TRACE"))
    fmt::print(stderr, "SLAM: {} scans processed, {} moved onto the home map\n",
               robot.slam().scans_processed(), robot.slam().home_relocalizations());
  run.collisions = robot.sim().collisions();
  run.final_state = planning::state_name(ex.state());
  run.message = eo.message;
  run.home_err_m = distance(robot.sim().true_pose(), start);
  run.map = robot.slam().map();
  run.coverage = explore_coverage(world, run.map);
  run.success = ex.state() == planning::ExploreState::kCompleted && run.home_err_m <= 0.05 &&
                run.collisions == 0;
  return run;
}

void save_explore_png(const sim::World& world, const ExploreRun& run, const std::string& path) {
  Plot p(fmt::format("exploration in '{}' (seed {}): {}, coverage {:.1f}%, home error {:.3f} m",
                     world.name, run.seed, run.final_state, 100 * run.coverage, run.home_err_m),
         "x [m]", "y [m]");
  p.background(slam_map_in_world(world, run.map));
  std::vector<double> x, y;
  for (const auto& t : run.truth) x.push_back(t.x), y.push_back(t.y);
  p.add_line(x, y, colors::kBlue, "robot (true)");
  if (!run.contacts.empty()) {
    Series c;
    c.lines = false;
    c.color = colors::kRed;
    c.label = fmt::format("wall contacts ({})", run.contacts.size());
    for (const auto& t : run.contacts) c.x.push_back(t.x), c.y.push_back(t.y);
    p.add(std::move(c));
  }
  p.save(path, 900, 900);
}

}  // namespace mbot::tools
