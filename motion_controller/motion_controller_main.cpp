// motion_controller: follows paths (motion_controller/path_follower.hpp) on the pose SLAM corrects.
//   subscribes CONTROLLER_PATH, ODOMETRY (one control step each), SLAM_POSE, MBOT_TIMESYNC (clock;
//              ODOMETRY stamped ahead of it is restamped, common/host_clock_lcm.hpp), LIDAR
//              (the guard: the speed is capped short of what the scans show in the robot's way)
//   publishes  CONTROLLER_TARGET (pose_xyt_t: where it steers, the waypoint or the lookahead
//              point; 10 Hz while following a path, for viewers),
//              MBOT_MOTOR_COMMAND (per ODOMETRY while following a path and for idle_command_s
//              after it; then quiet, so that a person may drive), PATH_RECIEVED (per path)
//   lockstep   with --lockstep NAME it acknowledges each ODOMETRY on SIM_ACK
//   settings   [controller] of --config profiles (config/controller/*.toml), flags override
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <mbot_lcm_msgs/mbot_motor_command_t.hpp>
#include <mbot_lcm_msgs/lidar_t.hpp>
#include <mbot_lcm_msgs/message_received_t.hpp>
#include <mbot_lcm_msgs/odometry_t.hpp>
#include <mbot_lcm_msgs/pose_xyt_t.hpp>
#include <mbot_lcm_msgs/robot_path_t.hpp>
#include <mbot_lcm_msgs/timestamp_t.hpp>

#include "common/host_clock_lcm.hpp"
#include "common/log_limit.hpp"
#include "common/messages_lcm.hpp"
#include "common/process_lcm.hpp"
#include "motion_controller/controller_node.hpp"
#include "motion_controller/controller_settings.hpp"

int main(int argc, char** argv) {
  using namespace mbot;
  control::FollowerOptions o;
  auto options = [&](CLI::App&, settings::Settings& s) {
    s.bind("controller", control::controller_fields(o));
  };
  return run_process(
      argc, argv, {"controller", "MBot motion controller"}, options, [&](const ProcessFlags& pf) {
        const ChannelNames name(
            pf.channel_overrides,
            {"CONTROLLER_PATH", "CONTROLLER_TARGET", "LIDAR", "MBOT_MOTOR_COMMAND",
             "MBOT_TIMESYNC", "ODOMETRY", "PATH_RECIEVED", "SIM_ACK", "SLAM_POSE"});
        control::ControllerNode node(o);
        WarnLimiter ignored;  // odometry that decodes but cannot be used
        int64_t steps = 0;
        Bus bus(pf.url);
        const auto& stop_requested = install_stop_signals();
        auto send = [&](const control::Command& c) {
          mbot_lcm_msgs::mbot_motor_command_t m{};
          m.utime = node.now_us(), m.trans_v = static_cast<float>(c.v);
          m.angular_v = static_cast<float>(c.w);
          bus.publish(name("MBOT_MOTOR_COMMAND"), m);
        };
        bus.subscribe<mbot_lcm_msgs::robot_path_t>(name("CONTROLLER_PATH"), [&](const auto& m) {
          auto path = from_lcm(m);  // MessageError (a non-finite waypoint): the bus drops it
          mbot_lcm_msgs::message_received_t ack{};
          ack.utime = node.now_us(), ack.creation_time = m.utime;
          ack.channel = name("CONTROLLER_PATH");
          bus.publish(name("PATH_RECIEVED"), ack);
          const size_t n = path.size();
          if (node.on_path(std::move(path), m.utime)) {
            spdlog::info("controller: empty path, stopping");
            send({});
          } else {
            spdlog::info("controller: new path with {} waypoints", n);
          }
        });
        bus.subscribe<mbot_lcm_msgs::pose_xyt_t>(name("SLAM_POSE"),
                                                 [&](const auto& m) { node.on_slam(from_lcm(m)); });
        bus.subscribe<mbot_lcm_msgs::timestamp_t>(name("MBOT_TIMESYNC"), [&](const auto& m) {
          if (!node.on_tick(m.utime)) return;
          spdlog::warn("controller: pose is stale (no ODOMETRY for {:.2f} s), stopping",
                       o.stale_timeout_s);
          send({});
        });
        WarnLimiter guarding;  // the guard holding the robot back, at most now and then
        bus.subscribe<mbot_lcm_msgs::lidar_t>(name("LIDAR"), [&](const auto& m) {
          // on the host's clock, as ODOMETRY once restamped; MessageError: the bus drops it
          if (o.guard.enabled) node.on_scan(from_lcm(m));
        });
        OdometryClock odometry_clock(bus, name("MBOT_TIMESYNC"), !pf.lockstep.empty(),
                                     "controller");
        bus.subscribe<mbot_lcm_msgs::odometry_t>(name("ODOMETRY"), [&](const auto& m) {
          std::optional<Pose2> odometry;
          try {
            odometry = from_lcm(m).pose;
          } catch (const MessageError& e) {
            ignored.warn(fmt::format("controller: ignoring {}", e.what()));  // still steps, acks
          }
          const int64_t utime = odometry_clock.to_host(m.utime);
          const auto c = node.on_odometry(utime, odometry);
          if (node.guarded() && c.v == 0.0)
            guarding.warn("controller: the lidar sees something in the robot's way, holding");
          if (node.commanding()) send(c);
          if (const auto t = node.target(); t && ++steps % 10 == 0)  // 10 Hz, for viewers
            bus.publish(name("CONTROLLER_TARGET"),
                        to_lcm<mbot_lcm_msgs::pose_xyt_t>({utime, *t}));
          if (node.just_completed()) spdlog::info("controller: path complete");
          publish_ack(bus, name("SIM_ACK"), m.utime, pf.lockstep);
        });
        spdlog::info("controller: {} mode, max v {:.2f} m/s, max w {:.2f} rad/s",
                     o.mode == control::Mode::kSmooth ? "smooth" : "rtr", o.max_v, o.max_w);
        while (!stop_requested) bus.handle(100);
        return 0;
      });
}
