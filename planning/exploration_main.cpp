// exploration: frontier exploration and return home (planning/exploration.hpp's state machine).
//   subscribes SLAM_MAP, SLAM_POSE, MBOT_TIMESYNC (the clock; in lockstep each tick is acked)
//   publishes  EXPLORATION_STATUS (exploration_status_t, every update), EXPLORATION_INFO
//              (exploration_info_t: reachable frontiers, target, message; when something changed),
//              CONTROLLER_PATH (each new path)
// Updates every --period seconds of bus time (sim time in simulation) once a map and a pose came.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <mbot_lcm_msgs/exploration_info_t.hpp>
#include <mbot_lcm_msgs/exploration_status_t.hpp>
#include <mbot_lcm_msgs/occupancy_grid_t.hpp>
#include <mbot_lcm_msgs/pose_xyt_t.hpp>
#include <mbot_lcm_msgs/robot_path_t.hpp>
#include <mbot_lcm_msgs/sim_ack_t.hpp>
#include <mbot_lcm_msgs/timestamp_t.hpp>
#include <optional>

#include "common/bus_lcm.hpp"
#include "common/occupancy_grid_lcm.hpp"
#include "planning/exploration.hpp"
#include "planning/planning_lcm.hpp"

int main(int argc, char** argv) {
  using namespace mbot;
  using namespace mbot::planning;
  CLI::App app{"MBot frontier exploration"};
  std::string url, lockstep;
  std::vector<std::string> overrides;
  ExplorationOptions o;
  double period = 0.5;
  int team = 0;
  app.add_option("--robot-radius", o.robot_radius, "m")->check(CLI::Range(0.0, 2.0));
  app.add_option("--home-tolerance", o.home_tolerance, "m on the SLAM pose")
      ->check(CLI::PositiveNumber);
  app.add_option("--min-frontier", o.min_frontier_cells, "cells")->check(CLI::Range(1, 100000));
  app.add_option("--progress-timeout", o.progress_timeout_s, "s without progress: blacklist")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-time", o.max_time_s, "s before FAILED")->check(CLI::PositiveNumber);
  app.add_option("--period", period, "s between updates")->check(CLI::Range(0.05, 10.0));
  app.add_option("--team", team, "team_number in EXPLORATION_STATUS");
  app.add_option("--lockstep", lockstep, "participant name for SIM_ACK");
  app.add_option("--lcm-url", url, "LCM provider URL");
  app.add_option("--channel", overrides, "channel override NAME=CHANNEL (repeatable)");
  CLI11_PARSE(app, argc, argv);
  try {
    const ChannelNames name(overrides, {"CONTROLLER_PATH", "EXPLORATION_INFO", "EXPLORATION_STATUS",
                                        "MBOT_TIMESYNC", "SIM_ACK", "SLAM_MAP", "SLAM_POSE"});
    Bus bus(url);
    const auto& stop_requested = mbot::install_stop_signals();
    Exploration ex(o);
    std::optional<OccupancyGrid> map;
    std::optional<Pose2> pose;
    int64_t now = 0, next_update = 0;
    int maps_rejected = 0;
    ExploreState last_state = ExploreState::kInitializing;
    bool waiting_reported = false, timesync_seen = false;
    auto update = [&]() {
      if (now < next_update) return;
      next_update = now + static_cast<int64_t>(period * 1e6);
      if (!map || !pose) {
        if (!waiting_reported && now > 5'000'000)
          spdlog::warn("exploration: waiting for {}", !map ? name("SLAM_MAP") : name("SLAM_POSE"));
        waiting_reported = true;
        return;
      }
      const auto out = ex.update(*map, *pose, now * 1e-6);
      mbot_lcm_msgs::exploration_status_t st{};
      st.utime = now;
      st.team_number = team;
      st.state = static_cast<int8_t>(out.state);
      st.status = out.state == ExploreState::kCompleted ? st.STATUS_COMPLETE
                  : out.state == ExploreState::kFailed  ? st.STATUS_FAILED
                                                        : st.STATUS_IN_PROGRESS;
      if (out.new_path) bus.publish(name("CONTROLLER_PATH"), path_to_lcm(out.path, now));
      if (out.new_path || !out.message.empty() || out.state != last_state ||
          !out.frontier_goals.empty()) {
        mbot_lcm_msgs::exploration_info_t info{};
        info.utime = now;
        info.state = st.state;
        for (auto [x, y] : out.frontier_goals)
          info.frontier_x.push_back(static_cast<float>(x)),
              info.frontier_y.push_back(static_cast<float>(y));
        info.num_frontiers = static_cast<int32_t>(info.frontier_x.size());
        info.target_x = static_cast<float>(out.target_x);
        info.target_y = static_cast<float>(out.target_y);
        info.message = out.message;
        bus.publish(name("EXPLORATION_INFO"), info);
      }
      bus.publish(name("EXPLORATION_STATUS"), st);
      if (out.state != last_state || !out.message.empty())
        spdlog::info("exploration: t={:.1f} s {}{}{}", now * 1e-6, state_name(out.state),
                     out.message.empty() ? "" : ": ", out.message);
      last_state = out.state;
    };
    bus.subscribe<mbot_lcm_msgs::occupancy_grid_t>(name("SLAM_MAP"), [&](const auto& m) {
      try {
        map = grid_from_lcm(m);
      } catch (const std::exception& e) {
        if (maps_rejected++ == 0) spdlog::warn("exploration: {} (ignored)", e.what());
      }
    });
    bus.subscribe<mbot_lcm_msgs::pose_xyt_t>(name("SLAM_POSE"), [&](const auto& m) {
      if (std::isfinite(m.x) && std::isfinite(m.y) && std::isfinite(m.theta))
        pose = Pose2{m.x, m.y, m.theta};
      if (!timesync_seen) now = std::max(now, m.utime), update();  // no clock channel: poses
    });
    bus.subscribe<mbot_lcm_msgs::timestamp_t>(name("MBOT_TIMESYNC"), [&](const auto& m) {
      now = std::max(now, m.utime);
      timesync_seen = true;
      update();
      publish_ack(bus, name("SIM_ACK"), m.utime, lockstep);
    });
    spdlog::info("exploration: robot radius {:.2f} m, update every {:.2f} s", o.robot_radius,
                 period);
    while (!stop_requested) bus.handle(100);
    spdlog::info("exploration: stopped in {}; {} bad messages, {} maps rejected",
                 state_name(ex.state()), bus.bad_messages(), maps_rejected);
  } catch (const std::exception& e) {
    spdlog::error("exploration: {}", e.what());
    return 2;
  }
  return 0;
}
