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
#include <csignal>
#include <mbot_lcm_msgs/lidar_t.hpp>
#include <mbot_lcm_msgs/mbot_wheel_pwm_t.hpp>

#include "common/messages_lcm.hpp"
#include "common/process_lcm.hpp"
#include "mbot_firmware/firmware_settings.hpp"
#include "mission/task.hpp"
#include "sim/board_device.hpp"
#include "sim/lidar_link.hpp"
#include "sim/sim_lcm.hpp"
#include "sim/sim_settings.hpp"

namespace {
std::atomic<int> g_board_plug{0};  // SIGUSR1: the board's cable out, or back in
std::atomic<int> g_lidar_plug{0};  // SIGUSR2: the lidar's
}  // namespace

int main(int argc, char** argv) {
  using namespace mbot;
  sim::SimProcessOptions o;
  auto options = [&](CLI::App& app, settings::Settings& s) { o.add_to(app, s); };
  return run_process(
      argc, argv,
      {"sim", "MBot simulator", "comma-separated participants whose SIM_ACK each tick waits for"},
      options, [&](const ProcessFlags& pf) {
        const ChannelNames name(
            pf.channel_overrides,
            {"LIDAR", "MBOT_ENCODERS", "MBOT_IMU", "MBOT_TIMESYNC", "CAMERA_IMAGE",
             "MBOT_WHEEL_PWM", "SIM_ACK", "SIM_COLLISION", "TRUE_PALLETS", "TRUE_POSE"});
        if (!o.task_path.empty() && !o.world_path.empty())
          throw std::invalid_argument("--task names its world: give --task or --world, not both");
        const sim::World world =
            o.task_path.empty() ? sim::load_world_or_default(o.world_path)
                                : mission::load_task_world(mission::load_task(o.task_path), o.seed);
        sim::Simulator sim(world, o.sim, o.seed);
        Bus bus(pf.url);
        const auto& stop_requested = install_stop_signals();
        sim::Lockstep lockstep(bus, pf.lockstep, name("SIM_ACK"));
        sim::WarehouseLink warehouse(world, {}, o.servo_port);
        std::optional<sim::CameraLink> cam;
        std::optional<sim::LidarLink> lidar;
        if (!o.lidar_port.empty()) {
          lidar.emplace(o.lidar_port);
          spdlog::info("sim: RPLIDAR A1 on {} -> {} (SIGUSR2: unplug / plug)", o.lidar_port,
                       lidar->slave_path());
          std::signal(SIGUSR2, [](int) { ++g_lidar_plug; });
        }
        if (o.camera_on) cam.emplace(world, o.camera, o.seed);
        std::optional<sim::BoardDevice> board;
        if (!o.board_port.empty()) {
          o.firmware.calibration = fw::default_calibration();
          board.emplace(o.board_port, o.firmware);
          spdlog::info("sim: MBot board on {} -> {} (SIGUSR1: unplug / plug)", o.board_port,
                       board->slave_path());
          std::signal(SIGUSR1, [](int) { ++g_board_plug; });
        } else {
          bus.subscribe<mbot_lcm_msgs::mbot_wheel_pwm_t>(
              name("MBOT_WHEEL_PWM"), [&](const auto& m) { sim.set_pwm(m.left_pwm, m.right_pwm); });
        }
        sim::PacedDevice paced;
        if (board) {
          paced.fd = [&] { return board->fd(); };
          paced.serve = [&] { board->service(sim, sim::wall_us()); };
        }
        spdlog::info(
            "sim: world '{}' ({}x{} cells, {:.2f} m), start ({:.2f}, {:.2f}, {:.2f}), seed {}, {}",
            world.name, world.map.width, world.map.height, world.map.resolution, world.start.x,
            world.start.y, world.start.theta, o.seed,
            lockstep.active() ? fmt::format("lockstep with {}", pf.lockstep)
                              : fmt::format("speed x{}", o.speed));
        const int64_t tick_us = static_cast<int64_t>(1e6 / o.sim.control_hz);
        int64_t last_ticks[2] = {0, 0};
        sim::CollisionReporter collisions;
        const double wall0 = sim::steady_seconds();
        while (!stop_requested) {
          const int64_t t = sim.now_us();
          if (board) {  // the board reads its sensors and writes its frames before the tick
            sim::toggle_plug(*board, g_board_plug, "board", t);
            board->tick(sim);
          }
          const auto tick = sim::tick_messages(sim, last_ticks, !board);  // the sensors at t
          auto publish_tick = [&] {
            bus.publish(name("MBOT_TIMESYNC"), tick.timesync);
            bus.publish(name("TRUE_POSE"), tick.truth);
            if (!board) bus.publish(name("MBOT_IMU"), tick.imu);
          };
          publish_tick();
          const auto scan = sim.take_scan();
          if (lidar) {
            sim::toggle_plug(*lidar, g_lidar_plug, "lidar", t);
            lidar->update(scan ? &*scan : nullptr);
          } else if (scan)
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
              encoders();
            };
            if (!lockstep.wait(resend, stop_requested)) return 3;
            if (board && board->plugged() && !board->wait_for_tick_end(sim, sim::wall_us(), 500))
              spdlog::warn("sim: no end of tick from board_link at t={:.2f} s", t * 1e-6);
          } else if (board) {
            board->service(sim, sim::wall_us());
          } else {
            while (bus.raw().handleTimeout(0) > 0) {  // drain what arrived (PWM) without blocking
            }
          }
          sim.advance_to(t + tick_us);
          if (o.duration > 0 && sim.now_us() * 1e-6 >= o.duration) break;
          if (!lockstep.active() && o.speed > 0)
            sim::pace(bus, wall0, sim.now_us(), o.speed, stop_requested, paced);
        }
        spdlog::info("sim: stopped at t={:.2f} s, {} collisions, {} bad messages",
                     sim.now_us() * 1e-6, sim.collisions(), bus.bad_messages());
        if (board) sim::report_board(*board, o.board_stats);
        return 0;
      });
}
