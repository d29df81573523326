// mbot_firmware: the firmware's host build. Sits exactly where the microcontroller would:
//   subscribes MBOT_ENCODERS (one control tick per message), MBOT_IMU, MBOT_MOTOR_COMMAND,
//              RESET_ODOMETRY
//   publishes  MBOT_WHEEL_PWM, ODOMETRY (every tick), MBOT_WHEEL_SPEEDS, MBOT_FIRMWARE_STATUS
//              (10 Hz)
//   lockstep   with --lockstep NAME it acknowledges each tick on SIM_ACK
//   settings   [firmware] of --config profiles (config/firmware/*.toml), flags override
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <filesystem>

#include "common/log_limit.hpp"
#include "common/process_lcm.hpp"
#include "mbot_firmware/calibration.hpp"
#include "mbot_firmware/firmware_lcm.hpp"
#include "mbot_firmware/firmware_settings.hpp"

int main(int argc, char** argv) {
  using namespace mbot;
  fw::FirmwareConfig cfg;
  std::string calib = fw::default_calibration_path();
  auto options = [&](CLI::App& app, settings::Settings& s) {
    s.bind("firmware", fw::firmware_fields(cfg));
    app.add_option("--calibration", calib, "motor calibration TOML (from ./mbot calibrate)");
  };
  return run_process(
      argc, argv, {"firmware", "MBot firmware (host build, LCM bridge)"}, options,
      [&](const ProcessFlags& pf) {
        const ChannelNames name(
            pf.channel_overrides,
            {"MBOT_ENCODERS", "MBOT_FIRMWARE_STATUS", "MBOT_IMU", "MBOT_MOTOR_COMMAND",
             "MBOT_WHEEL_PWM", "MBOT_WHEEL_SPEEDS", "ODOMETRY", "RESET_ODOMETRY", "SIM_ACK"});
        if (std::filesystem::exists(calib)) {
          cfg.calibration = fw::load_calibration(calib);
          spdlog::info("firmware: calibration loaded from {}", calib);
        } else {
          spdlog::warn(
              "firmware: no calibration at {}; using built-in defaults (run ./mbot calibrate)",
              calib);
        }
        fw::Firmware fw(cfg);
        WarnLimiter ignored;  // commands that decode but cannot be used
        Bus bus(pf.url);
        const auto& stop_requested = install_stop_signals();
        fw::ImuSample imu;
        int64_t now = 0, last_tick = -1;
        mbot_lcm_msgs::odometry_t last_odom{};
        fw::TickPublisher ticks(bus, name);
        auto ack = [&](int64_t utime) { publish_ack(bus, name("SIM_ACK"), utime, pf.lockstep); };
        bus.subscribe<mbot_lcm_msgs::mbot_imu_t>(name("MBOT_IMU"),
                                                 [&](const auto& m) { imu = fw::from_lcm(m); });
        bus.subscribe<mbot_lcm_msgs::mbot_motor_command_t>(
            name("MBOT_MOTOR_COMMAND"), [&](const auto& m) {
              try {
                const auto [v, w] = fw::from_lcm(m);
                fw.set_command(v, w, now);
              } catch (const MessageError& e) {
                ignored.warn(fmt::format("firmware: ignoring {}", e.what()));
              }
            });
        bus.subscribe<mbot_lcm_msgs::odometry_t>(name("RESET_ODOMETRY"), [&](const auto& m) {
          const auto p = from_lcm(m).pose;
          fw.odometry().reset(
              {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.theta)});
          spdlog::info("firmware: odometry reset to ({:.2f}, {:.2f}, {:.2f})", p.x, p.y, p.theta);
        });
        bus.subscribe<mbot_lcm_msgs::mbot_encoder_t>(name("MBOT_ENCODERS"), [&](const auto& m) {
          if (m.utime <=
              last_tick) {  // a repeated tick (lockstep start-up) or time going backwards
            if (m.utime == last_tick) {
              bus.publish(name("ODOMETRY"),
                          last_odom);  // so a late-starting controller can ack too
              ack(m.utime);
            }
            return;
          }
          last_tick = now = m.utime;
          fw::FirmwareInputs in;
          in.now_us = m.utime;
          in.ticks[0] = m.leftticks, in.ticks[1] = m.rightticks;
          in.imu = imu;
          last_odom = ticks.publish(fw, fw.step(in), m.utime);
          ack(m.utime);
        });
        spdlog::info("firmware: running (gyro fusion {}, watchdog {:.2f} s)",
                     cfg.odometry.fuse_gyro ? "on" : "off", cfg.watchdog_timeout_s);
        while (!stop_requested) bus.handle(100);
        spdlog::info("firmware: stopped, {} bad messages dropped",
                     bus.bad_messages() + ignored.count());
        return 0;
      });
}
