// The firmware's control loop, one call per control tick: wheel speeds from encoder ticks,
// low-pass filtered; a body-velocity loop (v, w) whose corrected setpoint feeds two wheel-velocity
// PID loops with affine PWM feed-forward; odometry; and a command watchdog.
//
//   (v, w) cmd -> [body PI: v from wheels, w from gyro] -> inverse kinematics -> wheel setpoints
//             -> [feed-forward(calibration) + wheel PID] -> PWM duty
//
// Everything is explicit state and passed-in time (Crazyflie style), so the same code runs on the
// microcontroller, in the host bridge and in unit tests. No heap, no exceptions.
#pragma once

#include <cstdint>

#include "mbot_firmware/core/control.hpp"
#include "mbot_firmware/core/hal.hpp"
#include "mbot_firmware/core/odometry.hpp"

namespace mbot::fw {

struct FirmwareConfig {
  RobotGeometry geometry;
  MotorCalibration calibration;
  OdometryOptions odometry;
  PidGains wheel_pid{0.012f, 0.30f, 0.0f, 0.5f, 0.05f, 0.05f};  ///< duty per rad/s
  PidGains body_v_pid{0.0f, 4.0f, 0.0f, 0.3f, 0.05f, 0.002f};   ///< m/s correction per m/s error
  PidGains body_w_pid{0.0f, 4.0f, 0.0f, 1.0f, 0.05f, 0.01f};  ///< rad/s correction per rad/s error
  bool body_loop = true;
  float speed_filter_tau_s = 0.02f;
  float control_dt_s = 0.01f;  ///< nominal control period (100 Hz)
  /// Without a motor command this long the motors stop (0.3 s: the robot, coasting, stands still
  /// within 0.5 s of its commands stopping; the controller commands at the control rate).
  float watchdog_timeout_s = 0.3f;
  float max_wheel_speed = 25.0f;  ///< rad/s
  float max_duty = 1.0f;
};

struct FirmwareInputs {
  int64_t now_us = 0;
  int64_t ticks[2] = {0, 0};  ///< cumulative
  ImuSample imu;
};

struct FirmwareOutputs {
  float pwm[2] = {0.0f, 0.0f};
  float wheel_sp[2] = {0.0f, 0.0f};
  float wheel_meas[2] = {0.0f, 0.0f};
  float v_sp = 0.0f, w_sp = 0.0f;      ///< body setpoint after limits
  float v_meas = 0.0f, w_meas = 0.0f;  ///< measured body velocity
  int32_t dticks[2] = {0, 0};
};

class Firmware {
 public:
  explicit Firmware(const FirmwareConfig& cfg = {});

  /// A body-velocity command arrived (m/s, rad/s) at now_us.
  void set_command(float v, float w, int64_t now_us);
  FirmwareOutputs step(const FirmwareInputs& in);
  /// Reads the HAL, steps, and writes the PWM: the microcontroller's main loop body.
  FirmwareOutputs run_once(Hal& hal);

  const Odometry& odometry() const { return odom_; }
  Odometry& odometry() { return odom_; }
  bool watchdog_tripped() const { return tripped_; }
  int32_t watchdog_trips() const { return trips_; }
  int64_t last_command_us() const { return last_cmd_us_; }
  const FirmwareConfig& config() const { return cfg_; }
  void set_calibration(const MotorCalibration& c) { cfg_.calibration = c; }

 private:
  FirmwareConfig cfg_;
  Odometry odom_;
  LowPass speed_lp_[2];
  Pid wheel_pid_[2];
  Pid body_v_pid_, body_w_pid_;
  float v_cmd_ = 0.0f, w_cmd_ = 0.0f;
  int64_t last_cmd_us_ = -1;
  int64_t last_step_us_ = -1;
  int64_t last_ticks_[2] = {0, 0};
  bool tripped_ = true;  // no command yet: motors off
  bool ever_commanded_ = false;
  int32_t trips_ = 0;
};

}  // namespace mbot::fw
