// Firmware settings table (see firmware_settings.hpp).
#include "mbot_firmware/firmware_settings.hpp"

#include <filesystem>

#include "mbot_firmware/calibration.hpp"

namespace mbot::fw {

settings::Fields firmware_fields(FirmwareConfig& c) {
  settings::Fields f;
  auto& g = c.geometry;
  f.num("wheel_radius_left", g.wheel_radius[0], "", "m: nominal left wheel radius", 1e-3, 1)
      .num("wheel_radius_right", g.wheel_radius[1], "", "m: nominal right wheel radius", 1e-3, 1)
      .setter(
          "--wheel-radius", "m: nominal radius of both wheels",
          [&g](double r) { g.wheel_radius[0] = g.wheel_radius[1] = static_cast<float>(r); }, 1e-3,
          1)
      .num("track", g.track, "--track", "m: wheel separation", 1e-3, 10)
      .num("ticks_per_rev", g.ticks_per_rev, "--ticks-per-rev", "encoder ticks per revolution", 1,
           1e7)
      .flag("odometry.fuse_gyro", c.odometry.fuse_gyro, "--no-gyro-fusion",
            "heading increments from the gyro (the flag: encoder-only odometry)", true)
      .num("odometry.still_time_s", c.odometry.still_time_s, "",
           "s without ticks (quiet gyro) that count as standing still", 0.01, 100)
      .num("odometry.still_gyro_rate", c.odometry.still_gyro_rate, "",
           "rad/s: |gyro - bias| below this counts as quiet", 0, 10)
      .num("odometry.bias_tau_s", c.odometry.bias_tau_s, "", "s: gyro bias estimate time constant",
           0.01, 1000)
      .num("odometry.initial_bias", c.odometry.initial_bias, "", "rad/s", -1, 1)
      .num("odometry.gyro_scale", c.odometry.gyro_scale, "", "the gyro's rate / the true rate", 0.5,
           2)
      .flag("body_loop", c.body_loop, "", "body velocity loops around the wheel loops")
      .num("speed_filter_tau_s", c.speed_filter_tau_s, "", "s: wheel speed filter", 0, 10)
      .num("control_dt_s", c.control_dt_s, "", "s: nominal control period", 1e-4, 1)
      .num("watchdog_timeout_s", c.watchdog_timeout_s, "--watchdog-timeout",
           "s without MBOT_MOTOR_COMMAND before the motors stop", 1e-3, 100)
      .num("max_wheel_speed", c.max_wheel_speed, "", "rad/s", 0.1, 1000)
      .num("max_duty", c.max_duty, "", "PWM duty limit", 0, 1);
  return f;
}

std::string default_calibration_path() {
  return std::string(MBOT_SOURCE_DIR) + "/config/motor_calibration.toml";
}

MotorCalibration default_calibration(std::string* source) {
  const std::string path = default_calibration_path();
  if (std::filesystem::exists(path)) {
    if (source) *source = path;
    return load_calibration(path);
  }
  if (source) *source = "built-in defaults";
  return {};
}

}  // namespace mbot::fw
