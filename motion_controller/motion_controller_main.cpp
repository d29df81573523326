// motion_controller: follows paths (motion_controller/path_follower.hpp) on the pose SLAM corrects.
//   subscribes CONTROLLER_PATH, ODOMETRY (one control step each), SLAM_POSE, MBOT_TIMESYNC (clock)
//   publishes  MBOT_MOTOR_COMMAND (per ODOMETRY), PATH_RECIEVED (per path)
//   lockstep   with --lockstep NAME it acknowledges each ODOMETRY on SIM_ACK
//   settings   [controller] of --config profiles (config/controller/*.toml), flags override
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <mbot_lcm_msgs/message_received_t.hpp>
#include <mbot_lcm_msgs/mbot_motor_command_t.hpp>
#include <mbot_lcm_msgs/odometry_t.hpp>
#include <mbot_lcm_msgs/pose_xyt_t.hpp>
#include <mbot_lcm_msgs/robot_path_t.hpp>
#include <mbot_lcm_msgs/timestamp_t.hpp>

#include "common/messages_lcm.hpp"
#include "motion_controller/controller_settings.hpp"

int main(int argc, char** argv) {
  using namespace mbot;
  CLI::App app{"MBot motion controller"};
  control::FollowerOptions o;
  settings::Settings cfg;
  cfg.bind("controller", control::controller_fields(o));
  cfg.add_flags(app);
  ProcessFlags pf;
  pf.add_to(app);
  CLI11_PARSE(app, argc, argv);
  try {
    cfg.apply();
    const ChannelNames name(pf.channel_overrides,
                            {"CONTROLLER_PATH", "MBOT_MOTOR_COMMAND", "MBOT_TIMESYNC", "ODOMETRY",
                             "PATH_RECIEVED", "SIM_ACK", "SLAM_POSE"});
    control::PathFollower follower(o);
    control::PoseSource source(o.stale_timeout_s, o.stale_timeout_s);
    Bus bus(pf.url);
    const auto& stop_requested = install_stop_signals();
    int64_t now = 0, pending_utime = 0;
    bool stale_reported = false, was_done = true;
    std::optional<std::vector<Pose2>> pending;
    auto send = [&](double v, double w) {
      mbot_lcm_msgs::mbot_motor_command_t c{};
      c.utime = now, c.trans_v = static_cast<float>(v), c.angular_v = static_cast<float>(w);
      bus.publish(name("MBOT_MOTOR_COMMAND"), c);
    };
    bus.subscribe<mbot_lcm_msgs::robot_path_t>(name("CONTROLLER_PATH"), [&](const auto& m) {
      auto path = from_lcm(m);  // MessageError (a non-finite waypoint): the bus drops it
      // Applied at the first ODOMETRY later than the path's stamp, so in lockstep the start tick
      // does not depend on which of the two messages arrived first.
      pending = path, pending_utime = m.utime;
      mbot_lcm_msgs::message_received_t ack{};
      ack.utime = now, ack.creation_time = m.utime, ack.channel = name("CONTROLLER_PATH");
      bus.publish(name("PATH_RECIEVED"), ack);
      if (path.empty()) {
        spdlog::info("controller: empty path, stopping");
        follower.set_path({});
        pending.reset();
        send(0, 0);
      } else {
        spdlog::info("controller: new path with {} waypoints", path.size());
      }
    });
    bus.subscribe<mbot_lcm_msgs::pose_xyt_t>(name("SLAM_POSE"), [&](const auto& m) {
      const auto p = from_lcm(m);
      source.on_slam(p.pose, p.utime);
    });
    bus.subscribe<mbot_lcm_msgs::timestamp_t>(name("MBOT_TIMESYNC"), [&](const auto& m) {
      now = std::max(now, m.utime);
      if (!source.odom_fresh(now) && !follower.done() && !stale_reported) {
        spdlog::warn("controller: pose is stale (no ODOMETRY for {:.2f} s), stopping",
                     o.stale_timeout_s);
        send(0, 0);
        stale_reported = true;
      }
    });
    bus.subscribe<mbot_lcm_msgs::odometry_t>(name("ODOMETRY"), [&](const auto& m) {
      now = std::max(now, m.utime);
      try {
        const auto p = from_lcm(m);
        source.on_odometry(p.pose, p.utime);
        stale_reported = false;
      } catch (const MessageError& e) {
        spdlog::warn("controller: ignoring {}", e.what());  // still steps and acknowledges
      }
      if (pending && (m.utime > pending_utime || pending_utime - m.utime > 1'000'000)) {
        follower.set_path(*pending);
        pending.reset();
      }
      Pose2 pose;
      control::Command c;
      if (source.pose(now, pose)) c = follower.update(pose);
      send(c.v, c.w);
      if (follower.done() && !was_done) spdlog::info("controller: path complete");
      was_done = follower.done();
      publish_ack(bus, name("SIM_ACK"), m.utime, pf.lockstep);
    });
    spdlog::info("controller: {} mode, max v {:.2f} m/s, max w {:.2f} rad/s",
                 o.mode == control::Mode::kSmooth ? "smooth" : "rtr", o.max_v, o.max_w);
    while (!stop_requested) bus.handle(100);
  } catch (const std::exception& e) {
    spdlog::error("controller: {}", e.what());
    return 2;
  }
  return 0;
}
