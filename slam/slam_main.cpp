// slam: the SLAM process.
//   subscribes LIDAR, ODOMETRY, SLAM_MODE (run-time mode switch), TRUE_POSE (mapping mode only)
//   publishes  SLAM_POSE (per scan), SLAM_MAP (about 1 Hz), SLAM_PARTICLES (per processed scan)
//   lockstep   with --lockstep NAME it acknowledges each ODOMETRY on SIM_ACK after handling it
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <deque>
#include <mbot_lcm_msgs/lidar_t.hpp>
#include <mbot_lcm_msgs/odometry_t.hpp>
#include <mbot_lcm_msgs/pose_xyt_t.hpp>
#include <mbot_lcm_msgs/sim_ack_t.hpp>
#include <mbot_lcm_msgs/slam_mode_t.hpp>
#include <memory>

#include "common/bus_lcm.hpp"
#include "slam/slam.hpp"
#include "slam/slam_lcm.hpp"

int main(int argc, char** argv) {
  using namespace mbot;
  using namespace mbot::slam;
  CLI::App app{"MBot SLAM"};
  std::string url, mode_s = "full", map_path, lockstep;
  std::vector<std::string> overrides;
  SlamOptions o;
  app.add_option("--mode", mode_s, "full, mapping or localization")
      ->check(CLI::IsMember({"full", "mapping", "localization"}));
  app.add_option("--map", map_path, "map file for localization");
  app.add_option("--particles", o.pf.particles, "particle count")->check(CLI::Range(1, 1000000));
  app.add_option("--seed", o.seed, "random seed");
  mbot::slam::add_slam_model_options(app, o);
  app.add_option("--map-size", o.map_size_x, "map side (m), centered on the start")
      ->check(CLI::PositiveNumber);
  bool global = false;
  app.add_flag("--global", global, "global localization");
  app.add_option("--lockstep", lockstep, "participant name for SIM_ACK");
  app.add_option("--lcm-url", url, "LCM provider URL");
  app.add_option("--channel", overrides, "channel override NAME=CHANNEL (repeatable)");
  CLI11_PARSE(app, argc, argv);
  try {
    const ChannelNames name(overrides, {"LIDAR", "ODOMETRY", "SIM_ACK", "SLAM_MAP", "SLAM_MODE",
                                        "SLAM_PARTICLES", "SLAM_POSE", "TRUE_POSE"});
    o.mode = parse_mode(mode_s);
    o.map_size_y = o.map_size_x;
    o.map_origin_x = o.map_origin_y = -o.map_size_x / 2;
    o.global_localization = global;
    o.pf.max_range = o.mapper.max_range;
    std::optional<OccupancyGrid> fixed;
    if (!map_path.empty()) fixed = read_map(map_path);
    if (o.mode == Mode::kLocalization && !fixed)
      throw std::invalid_argument("--mode localization needs --map");
    auto make = [&](Mode m) {
      SlamOptions so = o;
      so.mode = m;
      if (fixed) {
        so.resolution = fixed->resolution;
        so.map_size_x = fixed->size_x(), so.map_size_y = fixed->size_y();
        so.map_origin_x = fixed->origin_x, so.map_origin_y = fixed->origin_y;
      }
      auto s = std::make_unique<Slam>(so);
      if (fixed && m == Mode::kLocalization) s->set_map(*fixed);
      return s;
    };
    std::unique_ptr<Slam> slam = make(o.mode);
    Bus bus(url);
    const auto& stop_requested = mbot::install_stop_signals();
    std::deque<LaserScan> pending;
    std::deque<std::pair<int64_t, Pose2>> truth;
    int64_t last_map = -10'000'000;
    auto process = [&]() {
      while (!pending.empty() && slam->odometry_covers(pending.front())) {
        const LaserScan s = pending.front();
        pending.pop_front();
        std::optional<Pose2> given;
        if (o.mode == Mode::kMapping && !truth.empty()) given = truth.back().second;
        const auto u = slam->add_scan(s, given);
        mbot_lcm_msgs::pose_xyt_t p{};
        p.utime = u.utime;
        p.x = static_cast<float>(u.pose.x), p.y = static_cast<float>(u.pose.y),
        p.theta = static_cast<float>(u.pose.theta);
        bus.publish(name("SLAM_POSE"), p);
        if (u.processed && o.mode != Mode::kMapping)
          bus.publish(name("SLAM_PARTICLES"), to_lcm(slam->filter().particles(), u.utime));
        if (u.utime - last_map >= 1'000'000) {
          bus.publish(name("SLAM_MAP"), to_lcm(slam->map(), u.utime));
          last_map = u.utime;
        }
      }
      while (pending.size() > 20) pending.pop_front();  // odometry stopped: do not grow forever
    };
    bus.subscribe<mbot_lcm_msgs::lidar_t>(name("LIDAR"), [&](const auto& m) {
      if (m.num_ranges < 0 || static_cast<size_t>(m.num_ranges) != m.ranges.size()) {
        spdlog::warn("slam: dropping a malformed scan ({} ranges for num_ranges {})",
                     m.ranges.size(), m.num_ranges);
        return;
      }
      pending.push_back(from_lcm(m));
      process();
    });
    bus.subscribe<mbot_lcm_msgs::pose_xyt_t>(name("TRUE_POSE"), [&](const auto& m) {
      if (o.mode == Mode::kMapping) truth.push_back({m.utime, {m.x, m.y, m.theta}});
      while (truth.size() > 100) truth.pop_front();
    });
    bus.subscribe<mbot_lcm_msgs::odometry_t>(name("ODOMETRY"), [&](const auto& m) {
      slam->add_odometry(m.utime, {m.x, m.y, m.theta});
      process();
      publish_ack(bus, name("SIM_ACK"), m.utime, lockstep);
    });
    bus.subscribe<mbot_lcm_msgs::slam_mode_t>(name("SLAM_MODE"), [&](const auto& m) {
      try {
        const Mode nm = m.mode == 0   ? Mode::kMapping
                        : m.mode == 1 ? Mode::kLocalization
                                      : Mode::kFull;
        if (!m.map_file.empty()) fixed = read_map(m.map_file);
        if (nm == Mode::kLocalization && !fixed) {
          if (slam->map().cells.empty()) throw std::invalid_argument("no map to localize in");
          fixed = slam->map();  // localize in the map built so far
        }
        o.mode = nm;
        slam = make(nm);
        spdlog::info("slam: switched to {} mode", mode_name(nm));
      } catch (const std::exception& e) {
        spdlog::error("slam: mode switch refused: {}", e.what());
      }
    });
    spdlog::info("slam: {} mode, {} particles", mode_name(o.mode), o.pf.particles);
    while (!stop_requested) bus.handle(100);
    const auto& st = slam->scan_stats();
    spdlog::info(
        "slam: stopped; {} scans, beams dropped: {} non-finite, {} non-positive, {} too short; {} "
        "bad messages; {} poses moved onto the home map",
        slam->scans_seen(), st.nonfinite, st.nonpositive, st.too_short, bus.bad_messages(),
        slam->home_relocalizations());
  } catch (const std::exception& e) {
    spdlog::error("slam: {}", e.what());
    return 2;
  }
  return 0;
}
