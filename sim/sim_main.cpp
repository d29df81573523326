// sim: the simulator process. Publishes what the MBot's hardware would sense and consumes what it
// would actuate.
//   publishes  MBOT_ENCODERS, MBOT_IMU (control rate), LIDAR (~8 Hz, per-beam times), TRUE_POSE,
//              MBOT_TIMESYNC (sim clock), SIM_COLLISION (on change and 1 Hz), TRUE_PALLETS (10 Hz)
//              CAMERA_IMAGE (--camera: 10 Hz of simulated time, raw 8-bit gray)
//   devices    --servo-port LINK: the fork servos (XL-320, Dynamixel 2.0) on a pseudo-terminal;
//              --lidar-port LINK: the lidar as an RPLIDAR A1 (LIDAR is then rplidar_driver's)
//              --board-port LINK: the MBot control board (our firmware core behind the stock
//              firmware's serial protocol; MBOT_ENCODERS and MBOT_IMU are then board_link's,
//              and the wheels take the board's duty, not MBOT_WHEEL_PWM); SIGUSR1 unplugs it
//              and plugs it back (SIGUSR2: the lidar)
//   settings   [camera] (config/camera/*.toml): the camera model the detector also reads
//   world      --world FILE, or --task FILE (its world, the start and pallets moved by --seed)
//   subscribes MBOT_WHEEL_PWM
//   lockstep   with --lockstep a,b: after each tick waits for a SIM_ACK from every participant
//   settings   [sim] of --config profiles (config/sim/*.toml: the robot and sensor model)
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <mbot_lcm_msgs/lidar_t.hpp>
#include <mbot_lcm_msgs/mbot_wheel_pwm_t.hpp>

#include "common/messages_lcm.hpp"
#include "common/process_lcm.hpp"
#include "common/realtime.hpp"
#include "mission/task.hpp"
#include "sim/devices_lcm.hpp"
#include "sim/sim_lcm.hpp"
#include "sim/sim_settings.hpp"

namespace {

mbot::sim::World world_of(const mbot::sim::SimProcessOptions& o) {
  using namespace mbot;
  if (!o.task_path.empty() && !o.world_path.empty())
    throw std::invalid_argument("--task names its world: give --task or --world, not both");
  return o.task_path.empty() ? sim::load_world_or_default(o.world_path)
                             : mission::load_task_world(mission::load_task(o.task_path), o.seed);
}

void say_started(const mbot::sim::World& w, const mbot::sim::SimProcessOptions& o,
                 const std::string& pace) {
  spdlog::info(
      "sim: world '{}' ({}x{} cells, {:.2f} m), start ({:.2f}, {:.2f}, {:.2f}), seed {}, {}",
      w.name, w.map.width, w.map.height, w.map.resolution, w.start.x, w.start.y, w.start.theta,
      o.seed, pace);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace mbot;
  sim::SimProcessOptions o;
  auto options = [&](CLI::App& app, settings::Settings& s) { o.add_to(app, s); };
  return run_process(
      argc, argv,
      {"sim", "MBot simulator", "comma-separated participants whose SIM_ACK each tick waits for"},
      options, [&](const ProcessFlags& pf) {
        const ChannelNames name(pf.channel_overrides,
                                {"LIDAR", "MBOT_ENCODERS", "MBOT_IMU", "MBOT_TIMESYNC",
                                 "CAMERA_IMAGE", "MBOT_WHEEL_PWM", "SIM_ACK", "SIM_COLLISION",
                                 "SIM_DEVICE_BYTES", "TRUE_PALLETS", "TRUE_POSE"});
        const sim::World world = world_of(o);
        sim::Simulator sim(world, o.sim, o.seed);
        if (const auto why = set_realtime_priority(o.rt_priority); !why.empty())
          spdlog::warn("sim: {}", why);
        Bus bus(pf.url);
        const auto& stop_requested = install_stop_signals();
        sim::Lockstep lockstep(bus, pf.lockstep, name("SIM_ACK"), o.lockstep_absent_s);
        sim::WarehouseLink warehouse(world, {}, o.servo_port);
        std::optional<sim::CameraLink> cam;
        if (o.camera_on) cam.emplace(world, o.camera, o.seed);
        sim::DeviceLinks devices(bus, name, o, sim);
        const sim::PacedDevice paced = devices.paced();
        say_started(world, o,
                    lockstep.active() ? fmt::format("lockstep with {}", pf.lockstep)
                                      : fmt::format("speed x{}", o.speed));
        const int64_t tick_us = static_cast<int64_t>(1e6 / o.sim.control_hz);
        int64_t last_ticks[2] = {0, 0};
        sim::CollisionReporter collisions;
        const double wall0 = sim::steady_seconds();
        while (!stop_requested) {
          const int64_t t = sim.now_us();
          devices.begin_tick(t);  // the board reads its sensors and writes before the tick
          const bool board = devices.board();
          const auto tick = sim::tick_messages(sim, last_ticks, !board);  // the sensors at t
          auto publish_tick = [&] {
            bus.publish(name("MBOT_TIMESYNC"), tick.timesync);
            bus.publish(name("TRUE_POSE"), tick.truth);
            if (!board) bus.publish(name("MBOT_IMU"), tick.imu);
          };
          publish_tick();
          const auto scan = sim.take_scan();
          if (!devices.lidar_scan(scan, t, lockstep.active()) && scan)
            bus.publish(name("LIDAR"), to_lcm(*scan));
          collisions.update(bus, name("SIM_COLLISION"), sim, t);
          warehouse.update(bus, name("TRUE_PALLETS"), sim);
          if (cam) cam->update(bus, name("CAMERA_IMAGE"), sim, warehouse.warehouse());
          lockstep.begin(t);
          auto encoders = [&] {  // last: the firmware's tick trigger
            if (!board) bus.publish(name("MBOT_ENCODERS"), tick.encoders);
          };
          encoders();
          if (lockstep.active()) {
            auto resend = [&] {
              publish_tick();
              devices.resend(t);
              encoders();
            };
            if (!lockstep.wait(resend, stop_requested)) return 3;
          }
          devices.end_tick(t, lockstep.active());
          if (!lockstep.active()) {
            while (bus.raw().handleTimeout(0) > 0) {  // drain what arrived (PWM) without blocking
            }
          }
          sim.advance_to(t + tick_us);
          if (o.duration > 0 && sim.now_us() * 1e-6 >= o.duration) break;
          if (!lockstep.active() && o.speed > 0)
            sim::pace(bus, wall0, sim.now_us(), o.speed, stop_requested, paced);
          lockstep.pace_while_absent(sim.now_us(), stop_requested, paced);
        }
        spdlog::info("sim: stopped at t={:.2f} s, {} collisions, {} bad messages",
                     sim.now_us() * 1e-6, sim.collisions(), bus.bad_messages());
        devices.report(o.board_stats);
        return 0;
      });
}
