// slam: the SLAM process (the logic is slam/slam_node.hpp).
//   subscribes LIDAR, ODOMETRY, SLAM_MODE (run-time mode switch), TRUE_POSE (mapping mode only),
//              MBOT_TIMESYNC (the host's clock: ODOMETRY stamped ahead of it is restamped)
//   publishes  SLAM_POSE (per scan), SLAM_MAP (about 1 Hz), SLAM_PARTICLES and SLAM_STATUS (per
//              processed scan: the filter's spread and the scan's fit)
//   lockstep   with --lockstep NAME it acknowledges each ODOMETRY on SIM_ACK after handling it
//   settings   [slam] of --config profiles (config/slam/*.toml), flags override
//   checkpoint --checkpoint FILE: the map and pose saved with each SLAM_MAP (about 1 Hz); a
//              restarted process resumes from it (slam/checkpoint.hpp); a clean stop removes it
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <mbot_lcm_msgs/lidar_t.hpp>
#include <mbot_lcm_msgs/odometry_t.hpp>
#include <mbot_lcm_msgs/pose_xyt_t.hpp>
#include <mbot_lcm_msgs/slam_mode_t.hpp>

#include "common/host_clock_lcm.hpp"
#include "common/log_limit.hpp"
#include "common/process_lcm.hpp"
#include "slam/slam_lcm.hpp"
#include "slam/slam_node.hpp"
#include "slam/slam_settings.hpp"

namespace {

/// SLAM_MODE: a run-time mode switch (a refused one says why).
void subscribe_mode(mbot::Bus& bus, const std::string& channel, mbot::slam::SlamNode& node) {
  using namespace mbot;
  using namespace mbot::slam;
  bus.subscribe<mbot_lcm_msgs::slam_mode_t>(channel, [&node](const auto& m) {
    try {
      const ModeRequest r = from_lcm(m);
      node.switch_mode(r.mode,
                       r.map_file.empty() ? std::nullopt : std::optional(read_map(r.map_file)),
                       r.start, r.pose);
      spdlog::info("slam: switched to {}", describe(r));
    } catch (const std::exception& e) {
      spdlog::error("slam: mode switch refused: {}", e.what());
    }
  });
}

}  // namespace

int main(int argc, char** argv) {
  using namespace mbot;
  using namespace mbot::slam;
  SlamOptions o;
  std::string map_path, checkpoint_path;
  auto options = [&](CLI::App& app, settings::Settings& s) {
    s.bind("slam", slam_fields(o));
    app.add_option("--map", map_path, "map file for localization");
    app.add_option("--checkpoint", checkpoint_path,
                   "save the map and pose here about once a second, and resume from it when "
                   "started again in the same run (a restart after a crash); removed at a clean "
                   "stop");
  };
  return run_process(argc, argv, {"slam", "MBot SLAM"}, options, [&](const ProcessFlags& pf) {
    const ChannelNames name(pf.channel_overrides,
                            {"LIDAR", "MBOT_TIMESYNC", "ODOMETRY", "SIM_ACK", "SLAM_MAP",
                             "SLAM_MODE", "SLAM_PARTICLES", "SLAM_POSE", "SLAM_STATUS",
                             "TRUE_POSE"});
    std::optional<OccupancyGrid> fixed;
    if (!map_path.empty()) fixed = read_map(map_path);
    SlamNode node(o, fixed);
    if (auto why = node.resume_from_file(checkpoint_path); !why.empty())
      spdlog::warn("slam: {}", why);
    WarnLimiter ignored;  // odometry that decodes but cannot be used
    Bus bus(pf.url);
    const auto& stop_requested = install_stop_signals();
    auto publish = [&] {
      for (const auto& out : node.take_outputs()) {
        const auto& u = out.update;
        bus.publish(name("SLAM_POSE"), to_lcm<mbot_lcm_msgs::pose_xyt_t>({u.utime, u.pose}));
        if (out.particles) {
          bus.publish(name("SLAM_PARTICLES"), to_lcm(node.slam().filter().particles(), u.utime));
          bus.publish(name("SLAM_STATUS"), to_lcm(node.status(u)));
        }
        if (out.map) bus.publish(name("SLAM_MAP"), to_lcm(node.slam().map(), u.utime));
        if (out.map)
          if (auto why = node.save_checkpoint(checkpoint_path); !why.empty())
            ignored.warn("slam: " + why);
      }
      if (auto note = node.take_note(); !note.empty()) spdlog::info("slam: {}", note);
    };
    bus.subscribe<mbot_lcm_msgs::lidar_t>(name("LIDAR"), [&](const auto& m) {
      node.on_scan(from_lcm(m));  // MessageError (a malformed scan): the bus counts and drops it
      publish();
    });
    bus.subscribe<mbot_lcm_msgs::pose_xyt_t>(name("TRUE_POSE"),
                                             [&](const auto& m) { node.on_truth(from_lcm(m)); });
    // the board's stamps on the host's clock, the scans' (common/host_clock_lcm.hpp)
    OdometryClock odometry_clock(bus, name("MBOT_TIMESYNC"), !pf.lockstep.empty(), "slam");
    bus.subscribe<mbot_lcm_msgs::odometry_t>(name("ODOMETRY"), [&](const auto& m) {
      try {
        auto odometry = from_lcm(m);
        odometry.utime = odometry_clock.to_host(odometry.utime);
        node.on_odometry(odometry);
        publish();
      } catch (const MessageError& e) {
        ignored.warn(fmt::format("slam: ignoring {}", e.what()));  // still acknowledged
      }
      publish_ack(bus, name("SIM_ACK"), m.utime, pf.lockstep);
    });
    subscribe_mode(bus, name("SLAM_MODE"), node);
    spdlog::info("slam: {} mode, {} particles", mode_name(o.mode), o.pf.particles);
    while (!stop_requested) bus.handle(100);
    if (!checkpoint_path.empty()) std::filesystem::remove(checkpoint_path);  // a clean stop
    const auto& s = node.slam();
    const auto& st = s.scan_stats();
    spdlog::info(
        "slam: stopped; {} scans, beams dropped: {} non-finite, {} non-positive, {} too short; {} "
        "bad messages; {} poses moved onto the home map",
        s.scans_seen(), st.nonfinite, st.nonpositive, st.too_short,
        bus.bad_messages() + ignored.count(), s.home_relocalizations());
    return 0;
  });
}
