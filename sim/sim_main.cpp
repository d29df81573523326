// sim: the simulator process. Publishes what the MBot's hardware would sense and consumes what it
// would actuate.
//   publishes  MBOT_ENCODERS, MBOT_IMU (control rate), LIDAR (~8 Hz, per-beam times), TRUE_POSE,
//              MBOT_TIMESYNC (sim clock), SIM_COLLISION (on change and 1 Hz)
//   subscribes MBOT_WHEEL_PWM
//   lockstep   with --lockstep a,b: after each tick waits for a SIM_ACK from every participant
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <mbot_lcm_msgs/lidar_t.hpp>
#include <mbot_lcm_msgs/mbot_encoder_t.hpp>
#include <mbot_lcm_msgs/mbot_imu_t.hpp>
#include <mbot_lcm_msgs/mbot_wheel_pwm_t.hpp>
#include <mbot_lcm_msgs/pose_xyt_t.hpp>
#include <mbot_lcm_msgs/sim_ack_t.hpp>
#include <mbot_lcm_msgs/sim_collision_t.hpp>
#include <mbot_lcm_msgs/timestamp_t.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "common/bus_lcm.hpp"
#include "sim/simulator.hpp"

int main(int argc, char** argv) {
  CLI::App app{"MBot simulator"};
  std::string world_path, url, lockstep;
  uint64_t seed = 1;
  double speed = 1.0, control_hz = 100.0, duration = 0.0;
  std::vector<std::string> overrides;
  app.add_option("--world", world_path, "world TOML (default: the embedded default maze)");
  app.add_option("--seed", seed, "random seed");
  app.add_option("--speed", speed, "real-time factor; 0 = as fast as possible")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--control-hz", control_hz, "encoder/IMU rate")->check(CLI::Range(10.0, 1000.0));
  app.add_option("--duration", duration,
                 "stop after this much simulated time (s); 0 = run until killed");
  app.add_option("--lockstep", lockstep,
                 "comma-separated participants whose SIM_ACK each tick waits for");
  app.add_option("--lcm-url", url, "LCM provider URL");
  app.add_option("--channel", overrides, "channel override NAME=CHANNEL (repeatable)");
  CLI11_PARSE(app, argc, argv);

  try {
    const mbot::ChannelNames name(
        overrides, {"LIDAR", "MBOT_ENCODERS", "MBOT_IMU", "MBOT_TIMESYNC", "MBOT_WHEEL_PWM",
                    "SIM_ACK", "SIM_COLLISION", "TRUE_POSE"});
    mbot::sim::World world = mbot::sim::load_world_or_default(world_path);
    mbot::sim::Simulator sim(world, mbot::sim::SimConfig{}, seed);
    mbot::Bus bus(url);
    const auto& stop_requested = mbot::install_stop_signals();

    std::set<std::string> participants;
    {
      std::stringstream ss(lockstep);
      std::string p;
      while (std::getline(ss, p, ','))
        if (!p.empty()) participants.insert(p);
    }
    const int64_t tick_us = static_cast<int64_t>(1e6 / control_hz);
    int64_t waiting_for = -1;
    std::set<std::string> acked;
    bus.subscribe<mbot_lcm_msgs::mbot_wheel_pwm_t>(
        name("MBOT_WHEEL_PWM"), [&](const auto& m) { sim.set_pwm(m.left_pwm, m.right_pwm); });
    bus.subscribe<mbot_lcm_msgs::sim_ack_t>(name("SIM_ACK"), [&](const auto& m) {
      if (m.utime == waiting_for) acked.insert(m.participant);
    });
    spdlog::info(
        "sim: world '{}' ({}x{} cells, {:.2f} m), start ({:.2f}, {:.2f}, {:.2f}), seed {}, {}",
        world.name, world.map.width, world.map.height, world.map.resolution, world.start.x,
        world.start.y, world.start.theta, seed,
        participants.empty() ? fmt::format("speed x{}", speed)
                             : fmt::format("lockstep with {}", lockstep));

    int64_t last_ticks[2] = {0, 0};
    int last_collisions = 0;
    int64_t last_coll_pub = -1'000'000;
    const auto wall0 = std::chrono::steady_clock::now();
    while (!stop_requested) {
      const int64_t t = sim.now_us();
      // sensors at time t
      mbot_lcm_msgs::mbot_encoder_t enc{};
      enc.utime = t;
      enc.leftticks = sim.ticks(0);
      enc.rightticks = sim.ticks(1);
      enc.left_delta = static_cast<int16_t>(enc.leftticks - last_ticks[0]);
      enc.right_delta = static_cast<int16_t>(enc.rightticks - last_ticks[1]);
      last_ticks[0] = enc.leftticks;
      last_ticks[1] = enc.rightticks;
      const auto r = sim.imu();
      mbot_lcm_msgs::mbot_imu_t imu{};
      imu.utime = t;
      for (int i = 0; i < 3; ++i) imu.gyro[i] = r.gyro[i], imu.accel[i] = r.accel[i];
      imu.tb_angles[2] = r.yaw;
      mbot_lcm_msgs::pose_xyt_t truth{};
      truth.utime = t;
      truth.x = static_cast<float>(sim.true_pose().x);
      truth.y = static_cast<float>(sim.true_pose().y);
      truth.theta = static_cast<float>(sim.true_pose().theta);
      mbot_lcm_msgs::timestamp_t ts{};
      ts.utime = t;
      bus.publish(name("MBOT_TIMESYNC"), ts);
      bus.publish(name("TRUE_POSE"), truth);
      bus.publish(name("MBOT_IMU"), imu);
      if (auto scan = sim.take_scan()) {
        mbot_lcm_msgs::lidar_t l{};
        l.utime = scan->utime;
        l.num_ranges = static_cast<int32_t>(scan->ranges.size());
        l.ranges = scan->ranges;
        l.thetas = scan->thetas;
        l.times = scan->times;
        l.intensities = scan->intensities;
        bus.publish(name("LIDAR"), l);
      }
      if (sim.collisions() != last_collisions || t - last_coll_pub >= 1'000'000) {
        if (sim.collisions() != last_collisions)
          spdlog::warn("sim: collision #{} at ({:.2f}, {:.2f})", sim.collisions(), truth.x,
                       truth.y);
        mbot_lcm_msgs::sim_collision_t c{};
        c.utime = t;
        c.in_contact = sim.in_contact();
        c.total_collisions = sim.collisions();
        c.x = truth.x;
        c.y = truth.y;
        bus.publish(name("SIM_COLLISION"), c);
        last_collisions = sim.collisions();
        last_coll_pub = t;
      }
      waiting_for = t;
      acked.clear();
      bus.publish(name("MBOT_ENCODERS"), enc);  // last: the firmware's tick trigger

      if (!participants.empty()) {
        // Participants may still be starting: re-send the tick's trigger every 0.5 s while waiting
        // (they ignore a tick they have already handled, and acknowledge it again).
        const bool first = t == 0;
        auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(first ? 30 : 10);
        auto resend = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
        while (!stop_requested && acked.size() < participants.size()) {
          bus.handle(50);
          if (std::chrono::steady_clock::now() > resend) {
            bus.publish(name("MBOT_TIMESYNC"), ts);
            bus.publish(name("TRUE_POSE"), truth);
            bus.publish(name("MBOT_IMU"), imu);
            bus.publish(name("MBOT_ENCODERS"), enc);
            resend = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
          }
          if (std::chrono::steady_clock::now() > deadline) {
            std::string missing;
            for (const auto& p : participants)
              if (!acked.count(p)) missing += p + " ";
            spdlog::error("sim: lockstep: no SIM_ACK for t={} from {}after {} s; stopping", t,
                          missing, first ? 30 : 10);
            return 3;
          }
        }
      } else {
        // drain whatever arrived (PWM) without blocking
        while (bus.raw().handleTimeout(0) > 0) {
        }
      }
      sim.advance_to(t + tick_us);
      if (duration > 0 && sim.now_us() * 1e-6 >= duration) break;
      if (participants.empty() && speed > 0) {
        const auto target =
            wall0 + std::chrono::microseconds(static_cast<int64_t>(sim.now_us() / speed));
        while (!stop_requested && std::chrono::steady_clock::now() < target) {
          const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                                target - std::chrono::steady_clock::now())
                                .count();
          bus.handle(static_cast<int>(std::max<int64_t>(0, left)));
        }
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
