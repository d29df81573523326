// motion_planning_server: plans a safe path to a requested goal on the latest SLAM map.
//   subscribes SLAM_MAP (occupancy_grid_t), SLAM_POSE (start), PATH_REQUEST (pose_xyt_t: the goal)
//   publishes  CONTROLLER_PATH (robot_path_t, start .. goal, headings along the path) and,
//              for every request, PLANNER_STATUS (planner_status_t: found or the reason why not)
// A start closer than the robot radius to an obstacle (SLAM noise near a wall) is moved to the
// nearest free cell within --start-snap; a goal in collision or outside the map is refused.
//   settings   [planner] of --config profiles (config/planner/*.toml), flags override
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <mbot_lcm_msgs/occupancy_grid_t.hpp>
#include <mbot_lcm_msgs/pose_xyt_t.hpp>

#include "common/messages_lcm.hpp"
#include "common/occupancy_grid_lcm.hpp"
#include "common/process_lcm.hpp"
#include "planning/planning_lcm.hpp"
#include "planning/planning_settings.hpp"

int main(int argc, char** argv) {
  using namespace mbot;
  using namespace mbot::planning;
  PlannerOptions o;
  auto options = [&](CLI::App&, settings::Settings& s) { s.bind("planner", planner_fields(o)); };
  return run_process(
      argc, argv, {"planner", "MBot motion planning server", ""}, options,
      [&](const ProcessFlags& pf) {
        const ChannelNames name(pf.channel_overrides, {"CONTROLLER_PATH", "PATH_REQUEST",
                                                       "PLANNER_STATUS", "SLAM_MAP", "SLAM_POSE"});
        Bus bus(pf.url);
        const auto& stop_requested = mbot::install_stop_signals();
        PlanningServer server(o);
        int64_t pose_utime = 0;
        int maps_rejected = 0;
        bus.subscribe<mbot_lcm_msgs::occupancy_grid_t>(name("SLAM_MAP"), [&](const auto& m) {
          try {
            auto g = grid_from_lcm(m);
            const int w = g.width, h = g.height;
            if (server.set_map(std::move(g)))
              spdlog::info("planner: the map changed size (now {} x {})", w, h);
          } catch (const std::exception& e) {
            if (maps_rejected++ == 0) spdlog::warn("planner: {} (ignored)", e.what());
          }
        });
        bus.subscribe<mbot_lcm_msgs::pose_xyt_t>(name("SLAM_POSE"), [&](const auto& m) {
          const auto p = from_lcm(m);
          server.set_pose(p.pose), pose_utime = p.utime;
        });
        bus.subscribe<mbot_lcm_msgs::pose_xyt_t>(name("PATH_REQUEST"), [&](const auto& goal) {
          const auto t0 = std::chrono::steady_clock::now();
          // a non-finite goal is answered (not dropped): the requester waits for PLANNER_STATUS
          const auto a =
              server.plan({goal.x, goal.y, goal.theta}, name("SLAM_MAP"), name("SLAM_POSE"));
          const double ms =
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                  .count();
          const int64_t utime = std::max(goal.utime, pose_utime);
          if (a.found) bus.publish(name("CONTROLLER_PATH"), to_lcm(a.path, utime));
          bus.publish(name("PLANNER_STATUS"), to_lcm(a, utime, goal.utime, ms));
          if (a.found)
            spdlog::info("planner: path to ({:.2f}, {:.2f}): {} waypoints, {:.2f} ms", goal.x,
                         goal.y, a.path.size(), ms);
          else
            spdlog::warn("planner: no path to ({:.2f}, {:.2f}): {}", goal.x, goal.y, a.reason);
        });
        spdlog::info("planner: robot radius {:.2f} m, proximity weight {:.1f} within {:.2f} m",
                     o.robot_radius, o.proximity_weight, o.band);
        while (!stop_requested) bus.handle(100);
        spdlog::info("planner: stopped; {} bad messages, {} maps rejected", bus.bad_messages(),
                     maps_rejected);
        return 0;
      });
}
