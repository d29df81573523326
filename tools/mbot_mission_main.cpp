// mbot_mission: the explore-and-return mission monitor of `./mbot demo`. It watches the stack
// (sim, firmware, controller, slam, exploration) until EXPLORATION_STATUS says COMPLETED or FAILED,
// then writes DIR (default out/demo/):
//   map.png        SLAM map (world frame) with the true and the SLAM trajectory
//   frontiers.png  the reachable frontiers the exploration saw, colored by time, and their count
//   frontiers.csv  t_s,count,x,y per frontier goal per decision (count only when there was none)
//   map.pgm/.yaml  the final SLAM map (map_server), map.map (course format)
//   report.json    time_s, distance_m, coverage, home_err_m, collisions, final_state, success, ...
// Exits 0 when the mission completed at home (<= --home-tolerance, truth) without collisions,
// 1 when it did not, 2 on errors.
//   subscribes TRUE_POSE, SIM_COLLISION, SLAM_MAP, SLAM_POSE, EXPLORATION_STATUS, EXPLORATION_INFO,
//              MBOT_TIMESYNC (acknowledged in lockstep)
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mbot_lcm_msgs/exploration_info_t.hpp>
#include <mbot_lcm_msgs/exploration_status_t.hpp>
#include <mbot_lcm_msgs/occupancy_grid_t.hpp>
#include <mbot_lcm_msgs/pose_xyt_t.hpp>
#include <mbot_lcm_msgs/sim_ack_t.hpp>
#include <mbot_lcm_msgs/sim_collision_t.hpp>
#include <mbot_lcm_msgs/timestamp_t.hpp>
#include <nlohmann/json.hpp>
#include <optional>

#include "common/bus_lcm.hpp"
#include "common/occupancy_grid_lcm.hpp"
#include "common/plot.hpp"
#include "planning/exploration.hpp"
#include "sim/world.hpp"
#include "tools/explore_eval.hpp"
#include "tools/slam_eval.hpp"

int main(int argc, char** argv) {
  using namespace mbot;
  CLI::App app{"MBot explore-and-return mission monitor"};
  std::string url, out_dir = "out/demo", world_path, lockstep;
  double timeout_s = 1500.0, home_tol = 0.05, wall_limit_min = 60;
  app.add_option("--out", out_dir, "output directory");
  app.add_option("--world", world_path, "world file the sim runs (default: the embedded maze)");
  app.add_option("--timeout", timeout_s, "simulated seconds before giving up")
      ->check(CLI::PositiveNumber);
  app.add_option("--home-tolerance", home_tol, "m: success radius around the start (truth)")
      ->check(CLI::PositiveNumber);
  app.add_option("--wall-limit", wall_limit_min, "minutes of wall time before giving up")
      ->check(CLI::PositiveNumber);
  app.add_option("--lockstep", lockstep, "participant name for SIM_ACK");
  app.add_option("--lcm-url", url, "LCM provider URL");
  CLI11_PARSE(app, argc, argv);
  try {
    const sim::World world = sim::load_world_or_default(world_path);
    Bus bus(url);
    const auto& stop_requested = mbot::install_stop_signals();
    std::vector<double> tx, ty, sx, sy;
    std::optional<Pose2> truth_start, truth_last;
    double distance_m = 0;
    int collisions = 0;
    int64_t now = 0;
    std::optional<OccupancyGrid> map;
    int8_t state = -1;
    bool done = false;
    struct FrontierRecord {
      double t;
      std::vector<std::pair<double, double>> pts;
    };
    std::vector<FrontierRecord> frontiers;
    std::vector<std::string> messages;
    bus.subscribe<mbot_lcm_msgs::pose_xyt_t>("TRUE_POSE", [&](const auto& m) {
      const Pose2 p{m.x, m.y, m.theta};
      if (!truth_start) truth_start = p;
      if (truth_last) distance_m += distance(*truth_last, p);
      truth_last = p;
      if (tx.empty() || std::hypot(tx.back() - p.x, ty.back() - p.y) > 0.02)
        tx.push_back(p.x), ty.push_back(p.y);
    });
    bus.subscribe<mbot_lcm_msgs::pose_xyt_t>("SLAM_POSE", [&](const auto& m) {
      const Pose2 w = compose(world.start, Pose2{m.x, m.y, m.theta});  // start frame -> world
      if (sx.empty() || std::hypot(sx.back() - w.x, sy.back() - w.y) > 0.02)
        sx.push_back(w.x), sy.push_back(w.y);
    });
    bus.subscribe<mbot_lcm_msgs::sim_collision_t>(
        "SIM_COLLISION", [&](const auto& m) { collisions = m.total_collisions; });
    bus.subscribe<mbot_lcm_msgs::occupancy_grid_t>("SLAM_MAP", [&](const auto& m) {
      try {
        map = grid_from_lcm(m);
      } catch (const std::exception& e) {
        spdlog::warn("mission: {}", e.what());
      }
    });
    bus.subscribe<mbot_lcm_msgs::exploration_status_t>("EXPLORATION_STATUS", [&](const auto& m) {
      if (m.state != state)
        spdlog::info("mission: t={:.1f} s exploration {}", m.utime * 1e-6,
                     planning::state_name(static_cast<planning::ExploreState>(m.state)));
      state = m.state;
      if (m.state == m.STATE_COMPLETED_EXPLORATION || m.state == m.STATE_FAILED_EXPLORATION)
        done = true;
    });
    bus.subscribe<mbot_lcm_msgs::exploration_info_t>("EXPLORATION_INFO", [&](const auto& m) {
      FrontierRecord r{m.utime * 1e-6, {}};
      for (size_t i = 0; i < m.frontier_x.size() && i < m.frontier_y.size(); ++i) {
        const Pose2 w = compose(world.start, Pose2{m.frontier_x[i], m.frontier_y[i], 0});
        r.pts.push_back({w.x, w.y});
      }
      if (!r.pts.empty()) frontiers.push_back(std::move(r));
      if (!m.message.empty()) messages.push_back(fmt::format("{:.1f}: {}", m.utime * 1e-6, m.message));
    });
    bus.subscribe<mbot_lcm_msgs::timestamp_t>("MBOT_TIMESYNC", [&](const auto& m) {
      now = std::max(now, m.utime);
      publish_ack(bus, "SIM_ACK", m.utime, lockstep);
    });
    spdlog::info("mission: exploring '{}' and returning home; output in {}", world.name, out_dir);
    const auto wall_start = std::chrono::steady_clock::now();
    int64_t last_report = 0;
    std::string why_stopped;
    while (!stop_requested && !done) {
      bus.handle(20);
      if (now - last_report >= 30'000'000) {
        last_report = now;
        spdlog::info("mission: t={:.0f} s, driven {:.1f} m, {} frontier updates, collisions {}",
                     now * 1e-6, distance_m, frontiers.size(), collisions);
      }
      if (now * 1e-6 > timeout_s) {
        why_stopped = fmt::format("not finished after {:.0f} s of sim time", timeout_s);
        break;
      }
      if (std::chrono::steady_clock::now() - wall_start >
          std::chrono::duration<double, std::ratio<60>>(wall_limit_min)) {
        why_stopped = "wall-time limit (is the sim running?)";
        break;
      }
    }
    if (stop_requested && !done) why_stopped = "interrupted";
    if (!why_stopped.empty()) spdlog::error("mission: {}", why_stopped);
    std::filesystem::create_directories(out_dir);
    const double home_err =
        truth_start && truth_last ? distance(*truth_start, *truth_last) : -1.0;
    const double coverage = map ? tools::explore_coverage(world, *map) : 0.0;
    const bool completed = state == mbot_lcm_msgs::exploration_status_t::STATE_COMPLETED_EXPLORATION;
    const bool success = completed && home_err >= 0 && home_err <= home_tol && collisions == 0;
    const std::string state_s =
        state < 0 ? "no status" : planning::state_name(static_cast<planning::ExploreState>(state));

    // pictures
    const std::string title = fmt::format("demo: exploration of '{}': {}, {:.0f} s, coverage "
                                          "{:.1f}%, home error {:.3f} m, {} collisions",
                                          world.name, state_s, now * 1e-6, 100 * coverage,
                                          home_err, collisions);
    Plot pm(title, "x [m]", "y [m]");
    if (map) pm.background(tools::slam_map_in_world(world, *map));
    else pm.background(world.map);
    pm.add_line(tx, ty, colors::kBlue, "true path (TRUE_POSE)");
    pm.add_line(sx, sy, colors::kOrange, "SLAM_POSE", true);
    if (truth_start) pm.add({{truth_start->x}, {truth_start->y}, colors::kGreen, "start", 2, false, true});
    pm.save(out_dir + "/map.png", 900, 900);

    Plot pf(fmt::format("reachable frontier goals over time ('{}')", world.name), "x [m]", "y [m]");
    if (map) pf.background(tools::slam_map_in_world(world, *map));
    const double t_end = std::max(1.0, now * 1e-6);
    const Color phase_colors[4] = {colors::kGreen, colors::kCyan, colors::kOrange, colors::kRed};
    for (int ph = 0; ph < 4; ++ph) {
      Series s;
      s.lines = false;
      s.color = phase_colors[ph];
      s.label = fmt::format("t {:.0f}-{:.0f} s", ph * t_end / 4, (ph + 1) * t_end / 4);
      for (const auto& r : frontiers)
        if (static_cast<int>(4 * r.t / t_end) == ph || (ph == 3 && r.t >= t_end))
          for (auto [x, y] : r.pts) s.x.push_back(x), s.y.push_back(y);
      pf.add(std::move(s));
    }
    pf.add_line(tx, ty, colors::kBlue, "true path");
    Plot pc("reachable frontiers", "t [s]", "count");
    std::vector<double> ct, cn;
    for (const auto& r : frontiers) ct.push_back(r.t), cn.push_back(static_cast<double>(r.pts.size()));
    pc.add({ct, cn, colors::kPurple, "frontiers", 2, false, true});
    save_grid({pf, pc}, 2, out_dir + "/frontiers.png", 800, 700);
    std::ofstream csv(out_dir + "/frontiers.csv");
    csv << "t_s,count,x,y\n";
    for (const auto& r : frontiers)
      for (auto [x, y] : r.pts) csv << fmt::format("{:.2f},{},{:.3f},{:.3f}\n", r.t, r.pts.size(), x, y);
    if (map) {
      write_course_map(*map, out_dir + "/map.map");
      write_map_server(*map, out_dir + "/map.pgm", out_dir + "/map.yaml");
    }
    nlohmann::json rep = {{"world", world.name},
                          {"success", success},
                          {"final_state", state_s},
                          {"time_s", now * 1e-6},
                          {"distance_m", distance_m},
                          {"coverage", coverage},
                          {"home_err_m", home_err},
                          {"collisions", collisions},
                          {"frontier_updates", frontiers.size()},
                          {"messages", messages},
                          {"stopped_because", why_stopped.empty() ? state_s : why_stopped},
                          {"wall_time_s", std::chrono::duration<double>(
                                              std::chrono::steady_clock::now() - wall_start)
                                              .count()}};
    std::ofstream(out_dir + "/report.json") << rep.dump(2) << "\n";
    fmt::print(
        "demo: {}: {} in {:.0f} s of sim time, driven {:.1f} m, coverage {:.1f}%, home error "
        "{:.3f} m, {} collisions\n      wrote {}/map.png, frontiers.png, frontiers.csv, "
        "report.json\n",
        success ? "SUCCESS" : "FAILED", state_s, now * 1e-6, distance_m, 100 * coverage, home_err,
        collisions, out_dir);
    return success ? 0 : 1;
  } catch (const std::exception& e) {
    spdlog::error("mission: {}", e.what());
    return 2;
  }
}
