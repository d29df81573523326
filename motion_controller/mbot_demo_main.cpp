// mbot_demo: the driver of the 1 m square demo (`./mbot launch square`; the explore-and-return
// mission of `./mbot demo` is planning/mbot_mission_main.cpp; the logic: square_demo.hpp). It
// sends the square path to the motion controller, records TRUE_POSE and ODOMETRY while the robot
// drives it, and writes out/demo/ (path.png: true vs estimated path over the world map,
// report.json). Exits 0 when the square was completed without collisions, 1 otherwise, 2 on
// errors.
//   subscribes TRUE_POSE, ODOMETRY, SLAM_POSE, SIM_COLLISION, MBOT_MOTOR_COMMAND, PATH_RECIEVED,
//              MBOT_TIMESYNC (acknowledged in lockstep)
//   publishes  CONTROLLER_PATH
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <mbot_lcm_msgs/mbot_motor_command_t.hpp>
#include <mbot_lcm_msgs/message_received_t.hpp>
#include <mbot_lcm_msgs/sim_collision_t.hpp>
#include <mbot_lcm_msgs/timestamp_t.hpp>

#include "common/messages_lcm.hpp"
#include "motion_controller/square_demo.hpp"

int main(int argc, char** argv) {
  using namespace mbot;
  CLI::App app{"MBot square demo driver"};
  std::string out_dir = "out/demo", world_path;
  int loops = 2;
  double size = 1.0, timeout_s = 300.0;
  app.add_option("--out", out_dir, "output directory");
  app.add_option("--world", world_path, "world file the sim runs (for the picture)");
  app.add_option("--loops", loops, "square loops")->check(CLI::Range(1, 20));
  app.add_option("--size", size, "square side, m")->check(CLI::Range(0.2, 3.0));
  app.add_option("--timeout", timeout_s, "simulated seconds before giving up");
  ProcessFlags pf;
  pf.add_to(app,
            "participant name: acknowledge each MBOT_TIMESYNC on SIM_ACK, so the path goes out at "
            "the same simulated time in every run");
  CLI11_PARSE(app, argc, argv);
  try {
    const sim::World world = sim::load_world_or_default(world_path);
    Bus bus(pf.url);
    const auto& stop_requested = install_stop_signals();
    control::SquareDemo demo(loops, size);
    bus.subscribe<mbot_lcm_msgs::pose_xyt_t>(
        "TRUE_POSE", [&](const auto& m) { demo.on_truth(from_lcm(m)); });
    bus.subscribe<mbot_lcm_msgs::odometry_t>("ODOMETRY",
                                             [&](const auto& m) { demo.on_odometry(from_lcm(m)); });
    bus.subscribe<mbot_lcm_msgs::pose_xyt_t>("SLAM_POSE",
                                             [&](const auto& m) { demo.on_slam(from_lcm(m)); });
    bus.subscribe<mbot_lcm_msgs::sim_collision_t>(
        "SIM_COLLISION", [&](const auto& m) { demo.on_collisions(m.total_collisions); });
    bus.subscribe<mbot_lcm_msgs::timestamp_t>("MBOT_TIMESYNC", [&](const auto& m) {
      if (demo.on_tick(m.utime)) bus.publish("CONTROLLER_PATH", to_lcm(demo.path(), m.utime));
      publish_ack(bus, "SIM_ACK", m.utime, pf.lockstep);
    });
    bus.subscribe<mbot_lcm_msgs::message_received_t>("PATH_RECIEVED", [&](const auto&) {
      if (demo.on_path_confirmed())
        spdlog::info("demo: controller confirmed the path ({} waypoints)", demo.path().size());
    });
    bus.subscribe<mbot_lcm_msgs::mbot_motor_command_t>("MBOT_MOTOR_COMMAND", [&](const auto& m) {
      demo.on_motor_command(m.utime, m.trans_v, m.angular_v);
    });
    spdlog::info("demo: driving a {:.1f} m square, {} loops", size, loops);
    const auto wall_start = std::chrono::steady_clock::now();
    int last_report = -1;
    while (!stop_requested && !demo.done()) {
      bus.handle(20);
      const int el = static_cast<int>(demo.elapsed_s() / 10);
      if (demo.confirmed() && el != last_report) {
        spdlog::info("demo: t={:.0f} s, odometry ({:.2f}, {:.2f}), collisions {}",
                     demo.now_us() * 1e-6, demo.odometry().x, demo.odometry().y, demo.collisions());
        last_report = el;
      }
      if (demo.elapsed_s() > timeout_s) {
        spdlog::error("demo: square not finished after {:.0f} s of sim time", timeout_s);
        break;
      }
      if (std::chrono::steady_clock::now() - wall_start > std::chrono::minutes(20)) {
        spdlog::error("demo: no progress (is the sim running?)");
        break;
      }
    }
    demo.write(out_dir, world);
    return demo.success() ? 0 : 1;
  } catch (const std::exception& e) {
    spdlog::error("demo: {}", e.what());
    return 2;
  }
}
