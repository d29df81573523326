// sim: the simulator process. Publishes what the MBot's hardware would sense and consumes what it
// would actuate.
//   publishes  MBOT_ENCODERS, MBOT_IMU (control rate), LIDAR (~8 Hz, per-beam times), TRUE_POSE,
//              MBOT_TIMESYNC (sim clock), SIM_COLLISION (on change and 1 Hz)
//   subscribes MBOT_WHEEL_PWM
//   lockstep   with --lockstep a,b: after each tick waits for a SIM_ACK from every participant
//   settings   [sim] of --config profiles (config/sim/*.toml: the robot and sensor model)
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <mbot_lcm_msgs/lidar_t.hpp>
#include <mbot_lcm_msgs/mbot_wheel_pwm_t.hpp>
#include <mbot_lcm_msgs/pose_xyt_t.hpp>
#include <mbot_lcm_msgs/timestamp_t.hpp>

#include "common/messages_lcm.hpp"
#include "sim/sim_lcm.hpp"
#include "sim/sim_settings.hpp"

int main(int argc, char** argv) {
  using namespace mbot;
  CLI::App app{"MBot simulator"};
  sim::SimConfig sc;
  settings::Settings cfg;
  cfg.bind("sim", sim::sim_fields(sc));
  cfg.add_flags(app);
  std::string world_path;
  uint64_t seed = 1;
  double speed = 1.0, control_hz = 100.0, duration = 0.0;
  app.add_option("--world", world_path, "world TOML (default: the embedded default maze)");
  app.add_option("--seed", seed, "random seed");
  app.add_option("--speed", speed, "real-time factor; 0 = as fast as possible")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--control-hz", control_hz, "encoder/IMU rate")->check(CLI::Range(10.0, 1000.0));
  app.add_option("--duration", duration,
                 "stop after this much simulated time (s); 0 = run until killed");
  ProcessFlags pf;
  pf.add_to(app, "comma-separated participants whose SIM_ACK each tick waits for");
  CLI11_PARSE(app, argc, argv);
  try {
    cfg.apply();
    const ChannelNames name(pf.channel_overrides,
                            {"LIDAR", "MBOT_ENCODERS", "MBOT_IMU", "MBOT_TIMESYNC",
                             "MBOT_WHEEL_PWM", "SIM_ACK", "SIM_COLLISION", "TRUE_POSE"});
    const sim::World world = sim::load_world_or_default(world_path);
    sim::Simulator sim(world, sc, seed);
    Bus bus(pf.url);
    const auto& stop_requested = install_stop_signals();
    sim::Lockstep lockstep(bus, pf.lockstep, name("SIM_ACK"));
    bus.subscribe<mbot_lcm_msgs::mbot_wheel_pwm_t>(
        name("MBOT_WHEEL_PWM"), [&](const auto& m) { sim.set_pwm(m.left_pwm, m.right_pwm); });
    spdlog::info(
        "sim: world '{}' ({}x{} cells, {:.2f} m), start ({:.2f}, {:.2f}, {:.2f}), seed {}, {}",
        world.name, world.map.width, world.map.height, world.map.resolution, world.start.x,
        world.start.y, world.start.theta, seed,
        lockstep.active() ? fmt::format("lockstep with {}", pf.lockstep)
                          : fmt::format("speed x{}", speed));
    const int64_t tick_us = static_cast<int64_t>(1e6 / control_hz);
    int64_t last_ticks[2] = {0, 0}, last_coll_pub = -1'000'000;
    int last_collisions = 0;
    const auto wall0 = std::chrono::steady_clock::now();
    while (!stop_requested) {
      const int64_t t = sim.now_us();
      // sensors at time t; MBOT_ENCODERS last: the firmware's tick trigger
      const auto enc = sim::encoders_to_lcm(sim, t, last_ticks);
      const auto imu = sim::to_lcm(sim.imu(), t);
      const auto truth = to_lcm<mbot_lcm_msgs::pose_xyt_t>({t, sim.true_pose()});
      mbot_lcm_msgs::timestamp_t ts{};
      ts.utime = t;
      auto publish_tick = [&] {
        bus.publish(name("MBOT_TIMESYNC"), ts);
        bus.publish(name("TRUE_POSE"), truth);
        bus.publish(name("MBOT_IMU"), imu);
      };
      publish_tick();
      if (auto scan = sim.take_scan()) bus.publish(name("LIDAR"), to_lcm(*scan));
      if (sim.collisions() != last_collisions || t - last_coll_pub >= 1'000'000) {
        if (sim.collisions() != last_collisions)
          spdlog::warn("sim: collision #{} at ({:.2f}, {:.2f})", sim.collisions(), truth.x,
                       truth.y);
        bus.publish(name("SIM_COLLISION"), sim::collision_to_lcm(sim, t));
        last_collisions = sim.collisions();
        last_coll_pub = t;
      }
      lockstep.begin(t);
      bus.publish(name("MBOT_ENCODERS"), enc);
      if (lockstep.active()) {
        auto resend = [&] {
          publish_tick();
          bus.publish(name("MBOT_ENCODERS"), enc);
        };
        if (!lockstep.wait(resend, stop_requested)) return 3;
      } else {
        while (bus.raw().handleTimeout(0) > 0) {  // drain what arrived (PWM) without blocking
        }
      }
      sim.advance_to(t + tick_us);
      if (duration > 0 && sim.now_us() * 1e-6 >= duration) break;
      if (!lockstep.active() && speed > 0) {
        const auto target =
            wall0 + std::chrono::microseconds(static_cast<int64_t>(sim.now_us() / speed));
        while (!stop_requested && std::chrono::steady_clock::now() < target)
          bus.handle(static_cast<int>(std::max<int64_t>(
              0, std::chrono::duration_cast<std::chrono::milliseconds>(
                     target - std::chrono::steady_clock::now())
                     .count())));
      }
    }
    spdlog::info("sim: stopped at t={:.2f} s, {} collisions, {} bad messages", sim.now_us() * 1e-6,
                 sim.collisions(), bus.bad_messages());
  } catch (const std::exception& e) {
    spdlog::error("sim: {}", e.what());
    return 2;
  }
  return 0;
}
