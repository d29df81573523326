// In-process exploration evaluation.
#include "evals/explore_eval.hpp"

#include <fmt/format.h>

#include <cmath>
#include <deque>
#include <filesystem>

#include "common/plot.hpp"
#include "evals/eval_common.hpp"
#include "evals/sim_robot.hpp"
#include "motion_controller/controller_settings.hpp"
#include "motion_controller/path_follower.hpp"
#include "planning/planning_settings.hpp"
#include "sim/sim_settings.hpp"
#include "sim/simulator.hpp"
#include "slam/slam_settings.hpp"
#include "slam/trajectory_error.hpp"

namespace mbot::evals {

namespace {
/// --trace: the pose graph's work, each time it moved the map.
void trace_graph(const slam::GraphBackend* g, int64_t now, double err, int64_t& seen) {
  if (!g || g->stats().corrections == seen) return;
  const auto& gs = g->stats();
  seen = gs.corrections;
  fmt::print(
      stderr,
      "t={:.1f} graph: {} nodes, closures {} accepted {} ambiguous {} through walls {} unconfirmed "
      "{} out, {} "
      "corrections; "
      "SLAM error now {:.3f} m\n",
      now * 1e-6, gs.nodes, gs.closures_accepted, gs.closures_ambiguous, gs.closures_through_walls,
      gs.closures_unconfirmed, gs.closures_rejected, gs.corrections, err);
}

/// The graph's loop closures against the truth (a false one: 0.1 m or 0.05 rad off).
void check_closures(const slam::GraphBackend& g, const std::vector<TimedPose>& truth,
                    ExploreRun& run, bool trace) {
  std::vector<int64_t> times;
  for (const auto& n : g.trajectory()) times.push_back(n.utime);
  const slam::ClosureTruth c = slam::check_closures(g.graph(), times, truth, 0);
  run.closures = c.closures, run.false_closures = c.false_closures;
  if (!trace) return;
  fmt::print(stderr,
             "closures: {} kept, {} false (error mean {:.3f} m, max {:.3f} m / {:.3f} rad)\n",
             c.closures, c.false_closures, c.mean_err_m, c.max_err_m, c.max_err_rad);
  for (int64_t t : c.false_at) fmt::print(stderr, "  false closure at t={:.1f}\n", t * 1e-6);
}

// One decision of the exploration for the log (and --trace), with the SLAM pose's error.
std::string decision_line(double t_s, const planning::ExplorationOutput& eo, const Pose2& pose,
                          double err) {
  return fmt::format(
      "t={:.1f} {} frontiers={} path={} pose=({:.2f}, {:.2f}) error={:.3f} target={} {}", t_s,
      planning::state_name(eo.state), eo.frontiers, eo.path.size(), pose.x, pose.y, err,
      eo.have_target ? fmt::format("({:.2f}, {:.2f})", eo.target_x, eo.target_y) : "none",
      eo.message);
}

}  // namespace

ExploreRun run_exploration(const sim::World& world, uint64_t seed, const ExploreSettings& st) {
  const double timeout_s = st.exploration.max_time_s;
  ExploreRun run;
  run.world = world.name;
  run.seed = seed;
  control::FollowerOptions fo = st.ctrl;
  fo.final_heading = false;
  control::PathFollower follower(fo);
  auto so = st.slam;
  so.map_size_x = so.map_size_y = 2 * std::max(world.map.size_x(), world.map.size_y()) + 2;
  so.map_origin_x = so.map_origin_y = -so.map_size_x / 2;
  SimRobotConfig rc;
  rc.sim = st.sim, rc.fw = sim_firmware_config(), rc.ctrl = fo, rc.seed = seed, rc.slam = so;
  SimRobot robot(world, rc);
  planning::Exploration ex(st.exploration);
  const Pose2 start = world.start;
  Pose2 last_truth = start;
  double next_explore = 0.0;
  planning::ExplorationOutput eo;
  double err_sq = 0;
  int64_t err_n = 0, graph_seen = 0;
  std::vector<TimedPose> truth;  // start frame, every tick: the closures are checked against it
  while (robot.now_us() * 1e-6 < timeout_s) {
    const int64_t now = robot.now_us();
    robot.sense();
    Pose2 pose;
    const bool have = robot.pose(pose);
    if (have && now * 1e-6 >= next_explore && now > 1'000'000) {
      next_explore = now * 1e-6 + st.exploration.update_period_s;
      const double err = distance(pose, relative(start, robot.sim().true_pose()));
      run.slam_err_max_m = std::max(run.slam_err_max_m, err);
      err_sq += err * err, ++err_n;
      if (st.trace) trace_graph(robot.slam().graph(), now, err, graph_seen);
      eo = ex.update(robot.slam().map(), pose, now * 1e-6);
      if (eo.new_path) follower.set_path(eo.path);
      if (eo.new_path || !eo.message.empty()) {
        run.log.push_back(decision_line(now * 1e-6, eo, pose, err));
        if (st.trace) fmt::print(stderr, "{}\n", run.log.back());
      }
      if (eo.state == planning::ExploreState::kCompleted ||
          eo.state == planning::ExploreState::kFailed)
        break;
    }
    control::Command c;
    if (have) c = robot.guarded(follower.update(pose));
    robot.act(c);
    const Pose2 t = robot.sim().true_pose();
    if (robot.sim().collisions() > static_cast<int>(run.contacts.size())) {
      run.contacts.push_back(t);
      run.log.push_back(fmt::format("t={:.1f} wall contact at ({:.2f}, {:.2f}, {:.2f})",
                                    robot.now_us() * 1e-6, t.x, t.y, t.theta));
      if (st.trace) fmt::print(stderr, "{}\n", run.log.back());
    }
    truth.push_back({robot.now_us(), relative(start, t)});
    run.distance_m += distance(t, last_truth);
    last_truth = t;
    if (run.truth.empty() || distance(run.truth.back(), t) > 0.02) run.truth.push_back(t);
  }
  run.time_s = robot.now_us() * 1e-6;
  run.slam_err_rms_m = err_n ? std::sqrt(err_sq / err_n) : 0.0;
  if (st.trace)
    fmt::print(stderr, "SLAM: {} scans processed, {} moved onto the home map\n",
               robot.slam().scans_processed(), robot.slam().home_relocalizations());
  if (const auto* g = robot.slam().graph()) check_closures(*g, truth, run, st.trace);
  run.collisions = robot.sim().collisions();
  run.state = planning::state_name(ex.state());
  run.message = eo.message;
  run.home_err_m = distance(robot.sim().true_pose(), start);
  run.map = robot.slam().map();
  run.unexplored = planning::unexplored_cells(world.map, world.start, run.map,
                                              st.mission.coverage_robot_radius);
  run.coverage = run.unexplored.coverage();
  run.success = ex.state() == planning::ExploreState::kCompleted &&
                run.home_err_m <= st.mission.success_radius && run.collisions == 0;
  return run;
}

void save_explore_png(const sim::World& world, const ExploreRun& run, const std::string& path) {
  Plot p(fmt::format("exploration in '{}' (seed {}): {}, coverage {:.1f}%, home error {:.3f} m",
                     world.name, run.seed, run.state, 100 * run.coverage, run.home_err_m),
         "x [m]", "y [m]");
  p.background(sim::start_frame_map_in_world(world, run.map));
  std::vector<double> x, y;
  for (const auto& t : run.truth) x.push_back(t.x), y.push_back(t.y);
  p.add_line(x, y, colors::kBlue, "robot (true)");
  planning::add_unexplored(p, run.unexplored);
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

namespace {

using json = nlohmann::json;

struct ExploreArgs {
  std::vector<std::string> worlds;
  int seeds = 20, first_seed = 1, jobs = 1;
  std::string json_path, png_dir = "out/eval";
  ExploreSettings run;
  EvalSettings cfg;
};

int run_explore(const ExploreArgs& a) {
  const auto worlds =
      a.worlds.empty()
          ? std::vector<std::string>{std::string(MBOT_SOURCE_DIR) + "/sim/worlds/simple_room.toml",
                                     "default",
                                     std::string(MBOT_SOURCE_DIR) +
                                         "/sim/worlds/course_sweep_exploration.toml"}
          : a.worlds;
  const int seeds = a.seeds, first_seed = a.first_seed, jobs = a.jobs;
  const auto& settings = a.run;
  const std::string& png_dir = a.png_dir;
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
  const auto results = run_parallel(
      tasks.size(), jobs,
      [&](size_t i) {
        return run_exploration(ws[tasks[i].first], static_cast<uint64_t>(tasks[i].second),
                               settings);
      },
      [&](size_t i, const ExploreRun& r) {
        fmt::print(stderr, "explore: {} seed {} done: {} ({:.0f} s)\n", ws[tasks[i].first].name,
                   tasks[i].second, r.success ? "success" : "FAILED", r.time_s);
      });
  fmt::print("{:<16} {:>4} {:>7} {:>9} {:>8} {:>8} {:>9} {:>4} {:>8} {:>8} {:>9}  {}\n", "world",
             "seed", "success", "home_err", "coverage", "time_s", "distance", "coll", "slam_rms",
             "slam_max", "closures", "state");
  for (size_t w = 0; w < ws.size(); ++w) {
    const auto& world = ws[w];
    int wok = 0;
    for (size_t i = 0; i < tasks.size(); ++i) {
      if (tasks[i].first != w) continue;
      const int s = tasks[i].second;
      const auto& r = *results[i];
      fmt::print(
          "{:<16} {:>4} {:>7} {:9.3f} {:8.3f} {:8.1f} {:9.1f} {:>4} {:8.3f} {:8.3f} {:>9}  {} {}\n",
          world.name, s, r.success ? "yes" : "NO", r.home_err_m, r.coverage, r.time_s, r.distance_m,
          r.collisions, r.slam_err_rms_m, r.slam_err_max_m,
          fmt::format("{}/{}", r.closures, r.false_closures), r.state, r.message);
      runs.push_back(r);
      wok += r.success;
      ok = ok && r.collisions == 0 &&
           (!r.success || (r.home_err_m <= settings.mission.success_radius &&
                            r.coverage >= settings.mission.min_coverage));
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
  write_json({{"runs", runs}, {"success_rate", rate}}, a.json_path);
  fmt::print("explore: success rate {:.0f}% ({}/{})\n", 100 * rate, ok_runs, total);
  return verdict("explore", ok, "targets met");
}

}  // namespace

void add_explore_eval(CLI::App& app, EvalContext& ctx) {
  auto a = std::make_shared<ExploreArgs>();
  auto& s = a->cfg.settings;
  auto& r = a->run;
  // the run's seed is each run's own; SLAM runs full, the controller's mode comes from a profile
  s.bind("slam", slam::slam_fields(r.slam).without_flag("seed").without_flag("mode").without_flag(
                     "global_localization"));
  s.bind("exploration", planning::exploration_fields(r.exploration));
  s.bind("controller", control::controller_fields(r.ctrl).without_flag("mode"));
  s.bind("sim", sim::sim_fields(r.sim));
  s.bind("mission", planning::mission_fields(r.mission));
  a->cfg.default_profiles = {"slam/explore", "controller/explore"};
  r.trace = ctx.explore_trace;
  auto* sub =
      add_eval(app, ctx, "explore", "explore a world until no frontier is left, then return home",
               a, run_explore);
  sub->add_option("--world", a->worlds, "world file(s); default: the shipped exploration worlds");
  sub->add_option("--seeds", a->seeds, "seeds per world")->check(CLI::Range(1, 1000));
  sub->add_option("--first-seed", a->first_seed, "seeds run from here")
      ->check(CLI::Range(1, 1000000));
  sub->add_option("--jobs", a->jobs, "runs in parallel (threads)")->check(CLI::Range(1, 64));
  sub->add_flag("--trace", r.trace, "print each decision and wall contact to stderr");
}

}  // namespace mbot::evals
