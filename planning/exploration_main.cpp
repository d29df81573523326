// exploration: frontier exploration and return home (planning/exploration.hpp's state machine).
//   subscribes SLAM_MAP, SLAM_POSE, MBOT_TIMESYNC (the clock; in lockstep each tick is acked)
//   publishes  EXPLORATION_STATUS (exploration_status_t, every update), EXPLORATION_INFO
//              (exploration_info_t: reachable frontiers, target, message; when something changed),
//              CONTROLLER_PATH (each new path)
// Updates every --period seconds of bus time (sim time in simulation) once a map and a pose came.
//   settings   [exploration] of --config profiles (config/exploration/*.toml), flags override
//   checkpoint --checkpoint FILE: the start time and home, written at the first update; a
//              restarted process of the same run continues from them; a clean stop removes it
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <mbot_lcm_msgs/exploration_info_t.hpp>
#include <mbot_lcm_msgs/exploration_status_t.hpp>
#include <mbot_lcm_msgs/occupancy_grid_t.hpp>
#include <mbot_lcm_msgs/pose_xyt_t.hpp>
#include <mbot_lcm_msgs/robot_path_t.hpp>
#include <mbot_lcm_msgs/sim_ack_t.hpp>
#include <mbot_lcm_msgs/timestamp_t.hpp>
#include <optional>

#include "common/messages_lcm.hpp"
#include "common/occupancy_grid_lcm.hpp"
#include "common/process_lcm.hpp"
#include "common/time_guard.hpp"
#include "planning/planning_lcm.hpp"
#include "planning/planning_settings.hpp"

int main(int argc, char** argv) {
  using namespace mbot;
  using namespace mbot::planning;
  ExplorationOptions o;
  int team = 0;
  std::string checkpoint_path;
  auto options = [&](CLI::App& app, settings::Settings& s) {
    s.bind("exploration", exploration_fields(o));
    app.add_option("--team", team, "team_number in EXPLORATION_STATUS");
    app.add_option("--checkpoint", checkpoint_path,
                   "keep the start and home here: a restart in the same run continues from them");
  };
  return run_process(
      argc, argv, {"exploration", "MBot frontier exploration"}, options,
      [&](const ProcessFlags& pf) {
        const ChannelNames name(pf.channel_overrides,
                                {"CONTROLLER_PATH", "EXPLORATION_INFO", "EXPLORATION_STATUS",
                                 "MBOT_TIMESYNC", "SIM_ACK", "SLAM_MAP", "SLAM_POSE"});
        Bus bus(pf.url);
        const auto& stop_requested = mbot::install_stop_signals();
        Exploration ex(o);
        ExplorationCheckpoint checkpoint(checkpoint_path);
        std::optional<OccupancyGrid> map;
        std::optional<Pose2> pose;
        int64_t now = 0, next_update = 0;
        TimeGuard clock;  // the bus clock: one bad stamp cannot move it (common/time_guard.hpp)
        int maps_rejected = 0;
        ExploreState last_state = ExploreState::kInitializing;
        bool waiting_reported = false, timesync_seen = false;
        auto update = [&]() {
          if (now < next_update) return;
          next_update = now + static_cast<int64_t>(o.update_period_s * 1e6);
          if (!map || !pose) {
            if (!waiting_reported && now > 5'000'000)
              spdlog::warn("exploration: waiting for {}", name(map ? "SLAM_POSE" : "SLAM_MAP"));
            waiting_reported = true;
            return;
          }
          std::vector<std::string> notes;
          const auto out = checkpoint.update(ex, *map, *pose, now * 1e-6, notes);
          for (const auto& n : notes) spdlog::info("exploration: {}", n);
          if (out.new_path) bus.publish(name("CONTROLLER_PATH"), to_lcm(out.path, now));
          if (out.new_path || !out.message.empty() || out.state != last_state ||
              !out.frontier_goals.empty())
            bus.publish(name("EXPLORATION_INFO"), info_to_lcm(out, now));
          bus.publish(name("EXPLORATION_STATUS"), status_to_lcm(out, now, team));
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
          if (!timesync_seen && clock.accept(m.utime))
            now = std::max(now, m.utime);  // no clock channel: poses
          pose = from_lcm(m).pose;
          if (!timesync_seen) update();
        });
        bus.subscribe<mbot_lcm_msgs::timestamp_t>(name("MBOT_TIMESYNC"), [&](const auto& m) {
          if (clock.accept(m.utime)) now = std::max(now, m.utime);  // one bad stamp: ignored
          timesync_seen = true;
          update();
          publish_ack(bus, name("SIM_ACK"), m.utime, pf.lockstep);
        });
        spdlog::info("exploration: robot radius {:.2f} m, update every {:.2f} s", o.robot_radius,
                     o.update_period_s);
        while (!stop_requested) bus.handle(100);
        checkpoint.remove();  // a clean stop
        spdlog::info(
            "exploration: stopped in {}; {} bad messages, {} maps rejected, {} times refused",
            state_name(ex.state()), bus.bad_messages(), maps_rejected, clock.refused());
        return 0;
      });
}
