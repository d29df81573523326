// slam_replay (./mbot slam): replays an LCM log (--log) or a CARMEN log (--carmen) through the SLAM
// library as fast as it can, with time taken from the log (slam/replay.hpp), and writes
// DIR/map.map, map.pgm + map.yaml, map.png, trajectory.txt; with TRUE_POSE in the log it prints the
// error of our poses beside the log's own SLAM_POSE (slam/replay_report.hpp).
//   settings   [slam] of --config profiles; default: none for LCM logs (the MBot-class defaults),
//              config/slam/carmen.toml for CARMEN logs; flags override
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <fstream>
#include <iostream>

#include "common/json_text.hpp"
#include "mbot_firmware/firmware_settings.hpp"
#include "slam/log_source_lcm.hpp"
#include "slam/replay_report.hpp"
#include "slam/slam_settings.hpp"

using namespace mbot;
using namespace mbot::slam;

namespace {
void progress(double frac) {
  static int last = -1;
  const int pct = static_cast<int>(frac * 100);
  if (pct == last) return;
  last = pct;
  std::fprintf(stderr, "\rslam [%-25s] %3d%%", std::string(pct / 4, '#').c_str(), pct);
  if (pct >= 100) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"replay a log through SLAM"};
  SlamOptions o;
  settings::Settings cfg;
  cfg.bind("slam", slam_fields(o));
  cfg.add_flags(app);
  std::string log, carmen, map_path, out = "out/slam", json_path, beam_times = "auto";
  std::vector<std::string> overrides;
  double fov_deg = 180.0;
  app.add_option("--log", log, "LCM log");
  app.add_option("--carmen", carmen, "CARMEN .clf log");
  app.add_option("--map", map_path, "map for localization (.map or .yaml)");
  app.add_option("--channel", overrides, "channel override NAME=CHANNEL, e.g. LIDAR=RPLIDAR_LASER");
  app.add_option("--out", out, "output directory");
  app.add_option("--json", json_path, "error statistics as JSON");
  LcmLogOptions lo;
  fw::FirmwareConfig fwc;  // the wheel geometry of --odometry-from-encoders ([firmware] profile)
  cfg.bind("firmware", fw::firmware_fields(fwc));
  app.add_flag("--lidar-flip", lo.flip_lidar,
               "LCM: negate every beam angle (a lidar with the other angle convention)");
  app.add_flag("--odometry-from-encoders", lo.odometry_from_encoders,
               "LCM: odometry from MBOT_ENCODERS (mbot_encoder_t) and the [firmware] wheel "
               "geometry, not from ODOMETRY");
  app.add_option("--fov-deg", fov_deg, "CARMEN: angular span of a FLASER scan, centered ahead")
      ->check(CLI::Range(1.0, 360.0));
  app.add_option(
         "--beam-times", beam_times,
         "per-beam times: log (as logged), auto (spread beams over the scan period when the "
         "log's times[] span almost nothing, as the course driver's do), start/end (spread, "
         "utime = first/last beam)")
      ->check(CLI::IsMember({"log", "auto", "start", "end"}));
  CLI11_PARSE(app, argc, argv);
  try {
    if (log.empty() == carmen.empty())
      throw std::invalid_argument("give exactly one of --log or --carmen");
    cfg.apply(carmen.empty() ? "" : "slam/carmen");
    std::optional<OccupancyGrid> map;
    if (!map_path.empty()) map = read_map(map_path);
    if (o.mode == Mode::kLocalization && !map)
      throw std::invalid_argument("--mode localization needs --map");
    const auto wall0 = std::chrono::steady_clock::now();
    SensorLog sensors;
    if (!carmen.empty()) {
      const auto c = read_carmen(carmen, fov_deg);
      if (c.scans.empty()) throw std::runtime_error(fmt::format("{}: no FLASER scans", carmen));
      if (c.bad_lines)
        fmt::print(stderr, "{}: skipped {} malformed FLASER lines (first: {})\n", carmen,
                   c.bad_lines, c.first_bad);
      sensors = from_carmen(c);
      if (map) o.resolution = map->resolution;
    } else {
      lo.geometry = fwc.geometry;
      lo.angle_sign = o.angle_sign;
      sensors = read_lcm_log(log,
                             ChannelNames(overrides, {"LIDAR", "MBOT_ENCODERS", "MBOT_IMU",
                                                      "ODOMETRY", "SLAM_POSE", "TRUE_POSE"}),
                             lo);
      if (map) o.fit_map_to(*map);
      if (o.mode == Mode::kLocalization && !sensors.truth.empty() && !o.global_localization)
        o.initial_pose = sensors.truth.front().pose;
      if (sensors.bad_messages)
        fmt::print(stderr, "skipped {} undecodable messages\n", sensors.bad_messages);
    }
    for (const auto& w : sensors.warnings) fmt::print(stderr, "slam: warning: {}\n", w);
    Slam slam(o);
    if (map) slam.set_map(*map);
    const auto result = replay(slam, sensors, parse_beam_times(beam_times), progress);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    auto j = report_replay(slam, sensors, result, wall);
    write_replay_outputs(slam, out, sensors, result);
    fmt::print("wrote {}/map.map, map.pgm, map.yaml, map.png, trajectory.txt\n", out);
    if (!json_path.empty()) std::ofstream(json_path) << json_text(j) << "\n";
  } catch (const std::exception& e) {
    std::cerr << "slam: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
