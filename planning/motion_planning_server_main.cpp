// motion_planning_server: plans a safe path to a requested goal on the latest SLAM map.
//   subscribes SLAM_MAP (occupancy_grid_t), SLAM_POSE (start), PATH_REQUEST (pose_xyt_t: the goal)
//   publishes  CONTROLLER_PATH (robot_path_t, start .. goal, headings along the path) and,
//              for every request, PLANNER_STATUS (planner_status_t: found or the reason why not)
// A start closer than the robot radius to an obstacle (SLAM noise near a wall) is moved to the
// nearest free cell within --start-snap; a goal in collision or outside the map is refused.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <mbot_lcm_msgs/occupancy_grid_t.hpp>
#include <mbot_lcm_msgs/planner_status_t.hpp>
#include <mbot_lcm_msgs/pose_xyt_t.hpp>
#include <mbot_lcm_msgs/robot_path_t.hpp>
#include <optional>

#include "common/bus_lcm.hpp"
#include "common/occupancy_grid_lcm.hpp"
#include "planning/astar.hpp"
#include "planning/frontiers.hpp"
#include "planning/planning_lcm.hpp"

int main(int argc, char** argv) {
  using namespace mbot;
  using namespace mbot::planning;
  CLI::App app{"MBot motion planning server"};
  std::string url;
  std::vector<std::string> overrides;
  DistanceGridOptions dopt;
  dopt.robot_radius = 0.12;
  AStarOptions ao;
  ao.proximity_weight = 5.0;
  ao.band = 0.35;
  double snap = 0.10, clearance_margin = 0.05;
  bool unknown_free = false;
  app.add_option("--robot-radius", dopt.robot_radius, "m: cells nearer to an obstacle are blocked")
      ->check(CLI::Range(0.0, 2.0));
  app.add_option("--proximity-weight", ao.proximity_weight,
                 "obstacle-proximity cost weight (0: off)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--band", ao.band, "m: proximity cost band")->check(CLI::PositiveNumber);
  app.add_option("--exponent", ao.exponent, "proximity cost exponent")->check(CLI::PositiveNumber);
  app.add_option("--start-snap", snap, "m: how far a start in collision may be moved")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--clearance-margin", clearance_margin,
                 "m beyond the robot radius that path simplification keeps")
      ->check(CLI::Range(0.0, 1.0));
  app.add_flag("--unknown-free", unknown_free, "plan through unknown cells");
  app.add_option("--lcm-url", url, "LCM provider URL");
  app.add_option("--channel", overrides, "channel override NAME=CHANNEL (repeatable)");
  CLI11_PARSE(app, argc, argv);
  dopt.unknown_is_obstacle = !unknown_free;
  try {
    const ChannelNames name(
        overrides, {"CONTROLLER_PATH", "PATH_REQUEST", "PLANNER_STATUS", "SLAM_MAP", "SLAM_POSE"});
    Bus bus(url);
    const auto& stop_requested = mbot::install_stop_signals();
    std::optional<OccupancyGrid> map;
    std::optional<CostGrid> cost;
    std::optional<Pose2> pose;
    int64_t pose_utime = 0;
    AStar astar;
    int maps_rejected = 0;
    bus.subscribe<mbot_lcm_msgs::occupancy_grid_t>(name("SLAM_MAP"), [&](const auto& m) {
      try {
        OccupancyGrid g = grid_from_lcm(m);
        if (map && (g.width != map->width || g.height != map->height))
          spdlog::info("planner: the map changed size ({} x {} -> {} x {})", map->width,
                       map->height, g.width, g.height);
        map = std::move(g);
        cost.reset();  // built on the next request
      } catch (const std::exception& e) {
        if (maps_rejected++ == 0) spdlog::warn("planner: {} (ignored)", e.what());
      }
    });
    bus.subscribe<mbot_lcm_msgs::pose_xyt_t>(name("SLAM_POSE"), [&](const auto& m) {
      if (std::isfinite(m.x) && std::isfinite(m.y) && std::isfinite(m.theta))
        pose = Pose2{m.x, m.y, m.theta}, pose_utime = m.utime;
    });
    bus.subscribe<mbot_lcm_msgs::pose_xyt_t>(name("PATH_REQUEST"), [&](const auto& goal) {
      mbot_lcm_msgs::planner_status_t st{};
      st.utime = std::max(goal.utime, pose_utime);
      st.request_utime = goal.utime;
      auto answer = [&](const std::string& reason) {
        st.reason = reason;
        bus.publish(name("PLANNER_STATUS"), st);
        if (st.found)
          spdlog::info("planner: path to ({:.2f}, {:.2f}): {} waypoints, {:.2f} ms", goal.x, goal.y,
                       st.path_length, st.plan_ms);
        else
          spdlog::warn("planner: no path to ({:.2f}, {:.2f}): {}", goal.x, goal.y, reason);
      };
      if (!std::isfinite(goal.x) || !std::isfinite(goal.y) || !std::isfinite(goal.theta))
        return answer("goal is not finite");
      if (!map) return answer("no map yet (nothing received on " + name("SLAM_MAP") + ")");
      if (!pose) return answer("no pose yet (nothing received on " + name("SLAM_POSE") + ")");
      const auto t0 = std::chrono::steady_clock::now();
      if (!cost) cost = make_cost_grid(fill_ray_gaps(*map), dopt);
      const int gx = map->cell_x(goal.x), gy = map->cell_y(goal.y);
      if (!map->in_bounds(gx, gy)) return answer("goal outside the map");
      int sx = map->cell_x(pose->x), sy = map->cell_y(pose->y);
      if (!map->in_bounds(sx, sy)) return answer("start (robot pose) outside the map");
      const auto s =
          nearest_free(*cost, sx, sy, static_cast<int>(std::floor(snap / map->resolution)));
      if (s.first >= 0) sx = s.first, sy = s.second;
      const auto r = astar.plan(*cost, sx, sy, gx, gy, ao);
      st.expansions = r.expansions;
      if (!r.found) {
        st.plan_ms = static_cast<float>(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count());
        return answer(r.reason);
      }
      auto path = simplify_path(*cost, r.cells, dopt.robot_radius + clearance_margin);
      path.front() = {
          pose->x, pose->y,
          path.size() > 1 ? std::atan2(path[1].y - pose->y, path[1].x - pose->x) : pose->theta};
      if (path.size() == 1)
        path.push_back({goal.x, goal.y, goal.theta});
      else
        path.back() = {goal.x, goal.y, goal.theta};
      st.plan_ms = static_cast<float>(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      st.found = true;
      st.path_length = static_cast<int32_t>(path.size());
      st.min_clearance_m = static_cast<float>(path_clearance(*cost, path));
      bus.publish(name("CONTROLLER_PATH"), path_to_lcm(path, st.utime));
      answer("ok");
    });
    spdlog::info("planner: robot radius {:.2f} m, proximity weight {:.1f} within {:.2f} m",
                 dopt.robot_radius, ao.proximity_weight, ao.band);
    while (!stop_requested) bus.handle(100);
    spdlog::info("planner: stopped; {} bad messages, {} maps rejected", bus.bad_messages(),
                 maps_rejected);
  } catch (const std::exception& e) {
    spdlog::error("planner: {}", e.what());
    return 2;
  }
  return 0;
}
