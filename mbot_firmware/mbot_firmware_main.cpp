// mbot_firmware: the firmware's host build. Sits exactly where the microcontroller would:
//   subscribes MBOT_ENCODERS (one control tick per message), MBOT_IMU, MBOT_MOTOR_COMMAND,
//              RESET_ODOMETRY
//   publishes  MBOT_WHEEL_PWM, ODOMETRY (every tick), MBOT_WHEEL_SPEEDS, MBOT_FIRMWARE_STATUS (10
//   Hz) lockstep   with --lockstep NAME it acknowledges each tick on SIM_ACK
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <mbot_lcm_msgs/mbot_encoder_t.hpp>
#include <mbot_lcm_msgs/mbot_firmware_status_t.hpp>
#include <mbot_lcm_msgs/mbot_imu_t.hpp>
#include <mbot_lcm_msgs/mbot_motor_command_t.hpp>
#include <mbot_lcm_msgs/mbot_wheel_pwm_t.hpp>
#include <mbot_lcm_msgs/mbot_wheel_speeds_t.hpp>
#include <mbot_lcm_msgs/odometry_t.hpp>
#include <mbot_lcm_msgs/sim_ack_t.hpp>

#include "common/bus_lcm.hpp"
#include "mbot_firmware/calibration.hpp"
#include "mbot_firmware/core/firmware.hpp"

int main(int argc, char** argv) {
  CLI::App app{"MBot firmware (host build, LCM bridge)"};
  std::string url, calib = std::string(MBOT_SOURCE_DIR) + "/config/motor_calibration.toml",
                   lockstep;
  std::vector<std::string> overrides;
  bool no_fusion = false;
  double watchdog = 0.5;
  float wheel_radius = 0.042f, track = 0.16f, ticks = 1632.0f;
  app.add_option("--calibration", calib, "motor calibration TOML (from ./mbot calibrate)");
  app.add_flag("--no-gyro-fusion", no_fusion, "publish encoder-only odometry");
  app.add_option("--watchdog-timeout", watchdog, "s without MBOT_MOTOR_COMMAND before motors stop")
      ->check(CLI::PositiveNumber);
  app.add_option("--wheel-radius", wheel_radius, "m")->check(CLI::PositiveNumber);
  app.add_option("--track", track, "wheel separation, m")->check(CLI::PositiveNumber);
  app.add_option("--ticks-per-rev", ticks, "encoder ticks per wheel revolution")
      ->check(CLI::PositiveNumber);
  app.add_option("--lockstep", lockstep, "participant name for SIM_ACK");
  app.add_option("--lcm-url", url, "LCM provider URL");
  app.add_option("--channel", overrides, "channel override NAME=CHANNEL (repeatable)");
  CLI11_PARSE(app, argc, argv);

  try {
    const mbot::ChannelNames name(
        overrides,
        {"MBOT_ENCODERS", "MBOT_FIRMWARE_STATUS", "MBOT_IMU", "MBOT_MOTOR_COMMAND",
         "MBOT_WHEEL_PWM", "MBOT_WHEEL_SPEEDS", "ODOMETRY", "RESET_ODOMETRY", "SIM_ACK"});
    mbot::fw::FirmwareConfig cfg;
    cfg.geometry.wheel_radius[0] = cfg.geometry.wheel_radius[1] = wheel_radius;
    cfg.geometry.track = track;
    cfg.geometry.ticks_per_rev = ticks;
    cfg.odometry.fuse_gyro = !no_fusion;
    cfg.watchdog_timeout_s = static_cast<float>(watchdog);
    if (std::filesystem::exists(calib)) {
      cfg.calibration = mbot::fw::load_calibration(calib);
      spdlog::info("firmware: calibration loaded from {}", calib);
    } else {
      spdlog::warn("firmware: no calibration at {}; using built-in defaults (run ./mbot calibrate)",
                   calib);
    }
    mbot::fw::Firmware fw(cfg);
    mbot::Bus bus(url);
    const auto& stop_requested = mbot::install_stop_signals();

    mbot::fw::ImuSample imu;
    int64_t now = 0, last_status = -1'000'000;
    bool was_tripped = true;
    bus.subscribe<mbot_lcm_msgs::mbot_imu_t>(name("MBOT_IMU"), [&](const auto& m) {
      if (std::isfinite(m.gyro[2])) {
        imu.gyro_z = m.gyro[2];
        imu.accel_x = m.accel[0];
        imu.accel_y = m.accel[1];
        imu.valid = true;
      }
    });
    bus.subscribe<mbot_lcm_msgs::mbot_motor_command_t>(
        name("MBOT_MOTOR_COMMAND"), [&](const auto& m) {
          if (!std::isfinite(m.trans_v) || !std::isfinite(m.angular_v)) {
            spdlog::warn("firmware: ignoring non-finite motor command");
            return;
          }
          fw.set_command(m.trans_v, m.angular_v, now);
        });
    bus.subscribe<mbot_lcm_msgs::odometry_t>(name("RESET_ODOMETRY"), [&](const auto& m) {
      fw.odometry().reset({m.x, m.y, m.theta});
      spdlog::info("firmware: odometry reset to ({:.2f}, {:.2f}, {:.2f})", m.x, m.y, m.theta);
    });
    int64_t last_tick = -1;
    mbot_lcm_msgs::odometry_t last_odom{};
    auto ack = [&](int64_t utime) { mbot::publish_ack(bus, name("SIM_ACK"), utime, lockstep); };
    bus.subscribe<mbot_lcm_msgs::mbot_encoder_t>(name("MBOT_ENCODERS"), [&](const auto& m) {
      if (m.utime <= last_tick) {  // a repeated tick (lockstep start-up) or time going backwards
        if (m.utime == last_tick) {
          bus.publish(name("ODOMETRY"), last_odom);  // so a late-starting controller can ack too
          ack(m.utime);
        }
        return;
      }
      last_tick = m.utime;
      now = m.utime;
      mbot::fw::FirmwareInputs in;
      in.now_us = m.utime;
      in.ticks[0] = m.leftticks;
      in.ticks[1] = m.rightticks;
      in.imu = imu;
      const auto out = fw.step(in);
      mbot_lcm_msgs::mbot_wheel_pwm_t pwm{};
      pwm.utime = m.utime;
      pwm.left_pwm = out.pwm[0];
      pwm.right_pwm = out.pwm[1];
      bus.publish(name("MBOT_WHEEL_PWM"), pwm);
      mbot_lcm_msgs::odometry_t od{};
      od.utime = m.utime;
      const auto& p = fw.odometry().pose();
      od.x = p.x, od.y = p.y, od.theta = p.theta;
      bus.publish(name("ODOMETRY"), od);
      last_odom = od;
      mbot_lcm_msgs::mbot_wheel_speeds_t ws{};
      ws.utime = m.utime;
      ws.left_cmd = out.wheel_sp[0], ws.right_cmd = out.wheel_sp[1];
      ws.left_meas = out.wheel_meas[0], ws.right_meas = out.wheel_meas[1];
      ws.left_pwm = out.pwm[0], ws.right_pwm = out.pwm[1];
      ws.v_cmd = out.v_sp, ws.w_cmd = out.w_sp, ws.v_meas = out.v_meas, ws.w_meas = out.w_meas;
      bus.publish(name("MBOT_WHEEL_SPEEDS"), ws);
      if (fw.watchdog_tripped() != was_tripped) {
        if (fw.watchdog_tripped())
          spdlog::warn("firmware: watchdog tripped: no motor command for {:.2f} s, motors stopped",
                       watchdog);
        else
          spdlog::info("firmware: motor commands arriving, watchdog clear");
        was_tripped = fw.watchdog_tripped();
      }
      if (m.utime - last_status >= 100'000) {
        mbot_lcm_msgs::mbot_firmware_status_t st{};
        st.utime = m.utime;
        st.watchdog_tripped = fw.watchdog_tripped();
        st.watchdog_trips = fw.watchdog_trips();
        st.calibration_loaded = fw.config().calibration.loaded;
        st.last_command_utime = fw.last_command_us();
        st.bad_messages = static_cast<int32_t>(bus.bad_messages());
        bus.publish(name("MBOT_FIRMWARE_STATUS"), st);
        last_status = m.utime;
      }
      ack(m.utime);
    });
    spdlog::info("firmware: running (gyro fusion {}, watchdog {:.2f} s)", no_fusion ? "off" : "on",
                 watchdog);
    while (!stop_requested) bus.handle(100);
    spdlog::info("firmware: stopped, {} bad messages dropped", bus.bad_messages());
  } catch (const std::exception& e) {
    spdlog::error("firmware: {}", e.what());
    return 2;
  }
  return 0;
}
