// mbot_demo: the driver of the 1 m square demo (`./mbot launch square`; the explore-and-return
// mission of `./mbot demo` is planning/mbot_mission_main.cpp). It sends the square path to the
// motion controller, records TRUE_POSE and ODOMETRY while the robot drives it, and writes
// out/demo/ (path.png: true vs estimated path over the world map, report.json). Exits 0 when the square was
// completed without collisions, 1 otherwise, 2 on errors.
//   subscribes TRUE_POSE, ODOMETRY, SIM_COLLISION, MBOT_MOTOR_COMMAND, PATH_RECIEVED, MBOT_TIMESYNC
//   publishes  CONTROLLER_PATH
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <mbot_lcm_msgs/mbot_motor_command_t.hpp>
#include <mbot_lcm_msgs/message_received_t.hpp>
#include <mbot_lcm_msgs/odometry_t.hpp>
#include <mbot_lcm_msgs/pose_xyt_t.hpp>
#include <mbot_lcm_msgs/robot_path_t.hpp>
#include <mbot_lcm_msgs/sim_ack_t.hpp>
#include <mbot_lcm_msgs/sim_collision_t.hpp>
#include <mbot_lcm_msgs/timestamp_t.hpp>
#include <nlohmann/json.hpp>

#include "common/messages_lcm.hpp"
#include "common/plot.hpp"
#include "motion_controller/path_follower.hpp"
#include "sim/world.hpp"

int main(int argc, char** argv) {
  using namespace mbot;
  CLI::App app{"MBot demo mission driver"};
  std::string url, out_dir = "out/demo", world_path, lockstep;
  int loops = 2;
  double size = 1.0, timeout_s = 300.0;
  app.add_option("--out", out_dir, "output directory");
  app.add_option("--world", world_path, "world file the sim runs (for the picture)");
  app.add_option("--loops", loops, "square loops")->check(CLI::Range(1, 20));
  app.add_option("--size", size, "square side, m")->check(CLI::Range(0.2, 3.0));
  app.add_option("--timeout", timeout_s, "simulated seconds before giving up");
  app.add_option("--lcm-url", url, "LCM provider URL");
  app.add_option("--lockstep", lockstep,
                 "participant name: acknowledge each MBOT_TIMESYNC on SIM_ACK, "
                 "so the path goes out at the same simulated time in every run");
  CLI11_PARSE(app, argc, argv);
  try {
    const sim::World world = sim::load_world_or_default(world_path);
    Bus bus(url);
    const auto& stop_requested = mbot::install_stop_signals();
    std::vector<Pose2> path;
    for (int i = 0; i < loops; ++i) {
      path.push_back({size, 0, kPi / 2});
      path.push_back({size, size, kPi});
      path.push_back({0, size, -kPi / 2});
      path.push_back({0, 0, 0});
    }
    std::vector<double> tx, ty, ox, oy, tt;
    Pose2 start;
    bool have_start = false, got_ack = false, moving = false, done = false;
    int collisions = 0;
    int64_t now = 0, t_first = -1, last_motion = 0, last_send = -10'000'000;
    Pose2 odom_last, truth_last;
    const double stale_s = control::FollowerOptions{}.stale_timeout_s;
    control::PoseSource source(stale_s, stale_s);
    std::vector<double> track_err;
    bus.subscribe<mbot_lcm_msgs::pose_xyt_t>("TRUE_POSE", [&](const auto& m) {
      const Pose2 p = from_lcm(m).pose;
      if (!have_start) start = p, have_start = true;
      const Pose2 r = relative(start, p);
      if (done) return;
      truth_last = r;
      if (t_first >= 0) {
        tx.push_back(r.x), ty.push_back(r.y);
        std::vector<Pose2> poly = {{0, 0, 0}};
        for (int i = 0; i < 4; ++i) poly.push_back(path[i]);
        track_err.push_back(control::distance_to_path(poly, r.x, r.y));
      }
    });
    bus.subscribe<mbot_lcm_msgs::odometry_t>("ODOMETRY", [&](const auto& m) {
      if (done) return;
      odom_last = from_lcm(m).pose;
      source.on_odometry(odom_last, m.utime);
      if (t_first >= 0) ox.push_back(m.x), oy.push_back(m.y), tt.push_back(m.utime * 1e-6);
    });
    bus.subscribe<mbot_lcm_msgs::pose_xyt_t>("SLAM_POSE", [&](const auto& m) {
      source.on_slam(from_lcm(m).pose, m.utime);
    });
    bus.subscribe<mbot_lcm_msgs::sim_collision_t>(
        "SIM_COLLISION", [&](const auto& m) { collisions = m.total_collisions; });
    auto send_path = [&]() {
      const auto msg = to_lcm(path, now);
      bus.publish("CONTROLLER_PATH", msg);
      last_send = now;
      if (t_first < 0) t_first = now;  // the mission clock starts when the path first goes out
    };
    bus.subscribe<mbot_lcm_msgs::timestamp_t>("MBOT_TIMESYNC", [&](const auto& m) {
      if (m.utime <= now && now > 0) {  // a repeated tick at lockstep start-up
      } else {
        now = m.utime;
        // 2 s at rest first (gyro bias), then the path; resent each second until confirmed.
        if (!got_ack && now - last_send >= 1'000'000 && now >= 2'000'000) send_path();
      }
      // Completion is judged in sim time, inside the tick, so a lockstep run repeats exactly.
      Pose2 ctrl_pose =
          odom_last;  // the pose the controller steers by (SLAM-corrected when present)
      source.pose(now, ctrl_pose);
      if (!done && t_first >= 0 && moving && now - last_motion > 1'000'000 &&
          (distance(odom_last, path.back()) < 0.05 || distance(ctrl_pose, path.back()) < 0.05))
        done = true;
      publish_ack(bus, "SIM_ACK", m.utime, lockstep);
    });
    bus.subscribe<mbot_lcm_msgs::message_received_t>("PATH_RECIEVED", [&](const auto&) {
      if (!got_ack) spdlog::info("demo: controller confirmed the path ({} waypoints)", path.size());
      got_ack = true;
    });
    bus.subscribe<mbot_lcm_msgs::mbot_motor_command_t>("MBOT_MOTOR_COMMAND", [&](const auto& m) {
      if (std::abs(m.trans_v) > 1e-4 || std::abs(m.angular_v) > 1e-4) {
        moving = true;
        last_motion = m.utime;
      }
    });
    spdlog::info("demo: driving a {:.1f} m square, {} loops", size, loops);
    const auto wall_start = std::chrono::steady_clock::now();
    int last_report = -1;
    while (!stop_requested && !done) {
      bus.handle(20);
      const int el = static_cast<int>((now - std::max<int64_t>(0, t_first)) / 10'000'000);
      if (got_ack && el != last_report) {
        spdlog::info("demo: t={:.0f} s, odometry ({:.2f}, {:.2f}), collisions {}", now * 1e-6,
                     odom_last.x, odom_last.y, collisions);
        last_report = el;
      }
      if (t_first >= 0 && (now - t_first) * 1e-6 > timeout_s) {
        spdlog::error("demo: square not finished after {:.0f} s of sim time", timeout_s);
        break;
      }
      if (std::chrono::steady_clock::now() - wall_start > std::chrono::minutes(20)) {
        spdlog::error("demo: no progress (is the sim running?)");
        break;
      }
    }
    std::filesystem::create_directories(out_dir);
    double se = 0;
    for (double e : track_err) se += e * e;
    const double rms = track_err.empty() ? 0 : std::sqrt(se / track_err.size());
    const double final_err = distance(odom_last, truth_last);
    const double home_err = std::hypot(truth_last.x, truth_last.y);
    nlohmann::json rep = {
        {"completed", done},      {"loops", loops},
        {"square_m", size},       {"duration_s", t_first >= 0 ? (now - t_first) * 1e-6 : 0.0},
        {"tracking_rms_m", rms},  {"odometry_final_err_m", final_err},
        {"home_err_m", home_err}, {"collisions", collisions},
        {"world", world.name}};
    std::ofstream(out_dir + "/report.json") << rep.dump(2) << "\n";
    Plot p(fmt::format("demo: {} x {:.1f} m square in '{}' (start frame)", loops, size, world.name),
           "x [m]", "y [m]");
    // world map in the start frame is only axis-aligned when start theta = 0; draw it shifted
    OccupancyGrid g = world.map;
    g.origin_x -= start.x;
    g.origin_y -= start.y;
    if (std::abs(start.theta) < 1e-6) p.background(g);
    p.set_xrange(-1.2, size + 1.2);
    p.set_yrange(-1.2, size + 1.2);
    std::vector<double> px = {0}, py = {0};
    for (int i = 0; i < 4; ++i) px.push_back(path[i].x), py.push_back(path[i].y);
    p.add_line(px, py, colors::kGray, "target", true);
    p.add_line(tx, ty, colors::kBlack, "true (TRUE_POSE)");
    p.add_line(ox, oy, colors::kBlue, "estimated (ODOMETRY)");
    p.save(out_dir + "/path.png", 800, 800);
    fmt::print(
        "demo: {}: tracking RMS {:.3f} m, odometry error at end {:.3f} m, home error {:.3f} m, "
        "{} collisions\n      wrote {}/path.png and {}/report.json\n",
        done ? "square completed" : "NOT completed", rms, final_err, home_err, collisions, out_dir,
        out_dir);
    return done && collisions == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    spdlog::error("demo: {}", e.what());
    return 2;
  }
}
