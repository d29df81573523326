// motion_controller: follows robot_path_t paths.
//   subscribes CONTROLLER_PATH, ODOMETRY, SLAM_POSE, MBOT_TIMESYNC
//   publishes  MBOT_MOTOR_COMMAND (on every ODOMETRY), PATH_RECIEVED (course spelling) on each path
//   stops      when the pose source goes stale (no ODOMETRY for 0.5 s of bus time) or an empty
//              path arrives
//   lockstep   with --lockstep NAME it acknowledges each ODOMETRY on SIM_ACK
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cmath>
#include <csignal>
#include <mbot_lcm_msgs/mbot_motor_command_t.hpp>
#include <mbot_lcm_msgs/message_received_t.hpp>
#include <mbot_lcm_msgs/odometry_t.hpp>
#include <mbot_lcm_msgs/pose_xyt_t.hpp>
#include <mbot_lcm_msgs/robot_path_t.hpp>
#include <mbot_lcm_msgs/sim_ack_t.hpp>
#include <mbot_lcm_msgs/timestamp_t.hpp>

#include "common/bus_lcm.hpp"
#include "motion_controller/path_follower.hpp"

int main(int argc, char** argv) {
  using namespace mbot;
  CLI::App app{"MBot motion controller"};
  std::string url, mode = "rtr", lockstep;
  std::vector<std::string> overrides;
  control::FollowerOptions o;
  double stale_s = 0.5;
  app.add_option("--mode", mode, "rtr or smooth")->check(CLI::IsMember({"rtr", "smooth"}));
  app.add_option("--max-v", o.max_v, "m/s cap");
  app.add_option("--max-w", o.max_w, "rad/s cap");
  app.add_option("--kp-forward", o.kp_forward, "forward P gain");
  app.add_option("--kp-turn", o.kp_turn, "turn P gain");
  app.add_option("--pos-tolerance", o.pos_tolerance, "m");
  app.add_option("--heading-tolerance", o.heading_tolerance, "rad");
  app.add_option("--lookahead", o.lookahead, "m (smooth mode)");
  app.add_option("--stale-timeout", stale_s, "s without pose before stopping")
      ->check(CLI::PositiveNumber);
  app.add_option("--lockstep", lockstep, "participant name for SIM_ACK");
  app.add_option("--lcm-url", url, "LCM provider URL");
  app.add_option("--channel", overrides, "channel override NAME=CHANNEL (repeatable)");
  CLI11_PARSE(app, argc, argv);
  o.mode = mode == "smooth" ? control::Mode::kSmooth : control::Mode::kRtr;

  try {
    const ChannelNames name(overrides, {"CONTROLLER_PATH", "MBOT_MOTOR_COMMAND", "MBOT_TIMESYNC",
                                        "ODOMETRY", "PATH_RECIEVED", "SIM_ACK", "SLAM_POSE"});
    control::PathFollower follower(o);
    control::PoseSource source(stale_s, stale_s);
    Bus bus(url);
    const auto& stop_requested = mbot::install_stop_signals();
    int64_t now = 0;
    bool stale_reported = false;
    std::vector<Pose2> pending;
    int64_t pending_utime = 0;
    bool have_pending = false;
    auto send = [&](double v, double w) {
      mbot_lcm_msgs::mbot_motor_command_t c{};
      c.utime = now;
      c.trans_v = static_cast<float>(v);
      c.angular_v = static_cast<float>(w);
      bus.publish(name("MBOT_MOTOR_COMMAND"), c);
    };
    bus.subscribe<mbot_lcm_msgs::robot_path_t>(name("CONTROLLER_PATH"), [&](const auto& m) {
      std::vector<Pose2> path;
      for (const auto& p : m.path) {
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.theta)) {
          spdlog::warn("controller: rejecting path with a non-finite waypoint");
          return;
        }
        path.push_back({p.x, p.y, p.theta});
      }
      // Applied at the first ODOMETRY later than the path's stamp, so in lockstep the start tick
      // does not depend on which of the two messages arrived first.
      pending = path;
      pending_utime = m.utime;
      have_pending = true;
      mbot_lcm_msgs::message_received_t ack{};
      ack.utime = now;
      ack.creation_time = m.utime;
      ack.channel = name("CONTROLLER_PATH");
      bus.publish(name("PATH_RECIEVED"), ack);
      if (path.empty()) {
        spdlog::info("controller: empty path, stopping");
        follower.set_path({});
        have_pending = false;
        send(0, 0);
      } else {
        spdlog::info("controller: new path with {} waypoints", path.size());
      }
    });
    bus.subscribe<mbot_lcm_msgs::pose_xyt_t>(name("SLAM_POSE"), [&](const auto& m) {
      source.on_slam({m.x, m.y, m.theta}, m.utime);
    });
    bus.subscribe<mbot_lcm_msgs::timestamp_t>(name("MBOT_TIMESYNC"), [&](const auto& m) {
      now = std::max(now, m.utime);
      if (!source.odom_fresh(now) && !follower.done() && !stale_reported) {
        spdlog::warn("controller: pose is stale (no ODOMETRY for {:.2f} s), stopping", stale_s);
        send(0, 0);
        stale_reported = true;
      }
    });
    bool was_done = true;
    bus.subscribe<mbot_lcm_msgs::odometry_t>(name("ODOMETRY"), [&](const auto& m) {
      now = std::max(now, m.utime);
      if (std::isfinite(m.x) && std::isfinite(m.y) && std::isfinite(m.theta)) {
        source.on_odometry({m.x, m.y, m.theta}, m.utime);
        stale_reported = false;
      }
      if (have_pending && (m.utime > pending_utime || pending_utime - m.utime > 1'000'000)) {
        follower.set_path(pending);
        have_pending = false;
      }
      Pose2 pose;
      control::Command c;
      if (source.pose(now, pose)) c = follower.update(pose);
      send(c.v, c.w);
      if (follower.done() && !was_done) spdlog::info("controller: path complete");
      was_done = follower.done();
      publish_ack(bus, name("SIM_ACK"), m.utime, lockstep);
    });
    spdlog::info("controller: {} mode, max v {:.2f} m/s, max w {:.2f} rad/s", mode, o.max_v,
                 o.max_w);
    while (!stop_requested) bus.handle(100);
  } catch (const std::exception& e) {
    spdlog::error("controller: {}", e.what());
    return 2;
  }
  return 0;
}
