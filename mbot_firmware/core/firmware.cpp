// Firmware control loop.
#include "mbot_firmware/core/firmware.hpp"

namespace mbot::fw {

namespace {
constexpr float kTwoPi = 6.28318530717959f;
}

Firmware::Firmware(const FirmwareConfig& cfg)
    : cfg_(cfg),
      odom_(cfg.geometry, cfg.odometry),
      speed_lp_{LowPass(cfg.speed_filter_tau_s), LowPass(cfg.speed_filter_tau_s)},
      wheel_pid_{Pid(cfg.wheel_pid), Pid(cfg.wheel_pid)},
      body_v_pid_(cfg.body_v_pid),
      body_w_pid_(cfg.body_w_pid) {}

void Firmware::set_command(float v, float w, int64_t now_us) {
  v_cmd_ = v;
  w_cmd_ = w;
  last_cmd_us_ = now_us;
  ever_commanded_ = true;
}

FirmwareOutputs Firmware::step(const FirmwareInputs& in) {
  FirmwareOutputs out;
  float dt = cfg_.control_dt_s;
  if (last_step_us_ >= 0) dt = static_cast<float>(in.now_us - last_step_us_) * 1e-6f;
  // Clamp dt to a sane range (PX4 habit): a stalled or jumping clock must not blow up the loops.
  dt = clampf(dt, 0.2f * cfg_.control_dt_s, 5.0f * cfg_.control_dt_s);
  const bool first = last_step_us_ < 0;
  last_step_us_ = in.now_us;

  for (int i = 0; i < 2; ++i) {
    const int64_t d = first ? 0 : in.ticks[i] - last_ticks_[i];
    last_ticks_[i] = in.ticks[i];
    out.dticks[i] = static_cast<int32_t>(d);
    const float omega = static_cast<float>(d) * kTwoPi / cfg_.geometry.ticks_per_rev / dt;
    out.wheel_meas[i] = speed_lp_[i].update(omega, dt);
  }
  odom_.update(out.dticks[0], out.dticks[1], in.imu.gyro_z, in.imu.valid, dt);

  const auto& g = cfg_.geometry;
  const float rl = g.wheel_radius[0], rr = g.wheel_radius[1];
  out.v_meas = 0.5f * (rl * out.wheel_meas[0] + rr * out.wheel_meas[1]);
  const float w_enc = (rr * out.wheel_meas[1] - rl * out.wheel_meas[0]) / g.track;
  out.w_meas = (cfg_.odometry.fuse_gyro && in.imu.valid) ? odom_.gyro_rate(in.imu.gyro_z) : w_enc;

  // Watchdog.
  const bool stale = !ever_commanded_ ||
                     static_cast<float>(in.now_us - last_cmd_us_) * 1e-6f > cfg_.watchdog_timeout_s;
  if (stale && !tripped_) ++trips_;
  tripped_ = stale;
  if (tripped_) {
    for (int i = 0; i < 2; ++i) wheel_pid_[i].reset();
    body_v_pid_.reset();
    body_w_pid_.reset();
    return out;
  }

  // Body loop.
  float v_sp = v_cmd_, w_sp = w_cmd_;
  const bool stop = v_cmd_ == 0.0f && w_cmd_ == 0.0f;
  if (stop) {  // a stop command stops: no body-loop correction may creep the wheels
    body_v_pid_.reset();
    body_w_pid_.reset();
  } else if (cfg_.body_loop) {
    v_sp += body_v_pid_.update(v_cmd_, out.v_meas, dt);
    w_sp += body_w_pid_.update(w_cmd_, out.w_meas, dt);
  }
  out.v_sp = v_sp;
  out.w_sp = w_sp;

  // Inverse kinematics to wheel setpoints, limited while keeping the v:w ratio.
  float sp[2] = {(v_sp - 0.5f * g.track * w_sp) / rl, (v_sp + 0.5f * g.track * w_sp) / rr};
  const float m = absf(sp[0]) > absf(sp[1]) ? absf(sp[0]) : absf(sp[1]);
  if (m > cfg_.max_wheel_speed) {
    const float s = cfg_.max_wheel_speed / m;
    sp[0] *= s;
    sp[1] *= s;
  }
  for (int i = 0; i < 2; ++i) {
    out.wheel_sp[i] = sp[i];
    const float ff = cfg_.calibration.duty_for(i, sp[i]);
    const float fb = wheel_pid_[i].update(sp[i], out.wheel_meas[i], dt);
    out.pwm[i] = clampf(ff + fb, -cfg_.max_duty, cfg_.max_duty);
    if (sp[i] == 0.0f && absf(out.wheel_meas[i]) < 0.05f) out.pwm[i] = 0.0f;  // rest: no hum
  }
  return out;
}

FirmwareOutputs Firmware::run_once(Hal& hal) {
  FirmwareInputs in;
  in.now_us = hal.micros();
  in.ticks[0] = hal.encoder_ticks(0);
  in.ticks[1] = hal.encoder_ticks(1);
  in.imu = hal.read_imu();
  const FirmwareOutputs out = step(in);
  hal.set_pwm(out.pwm[0], out.pwm[1]);
  return out;
}

}  // namespace mbot::fw
