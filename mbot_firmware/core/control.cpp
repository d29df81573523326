// Low-pass filter and conditional-integrator PID.
#include "mbot_firmware/core/control.hpp"

#include <cmath>

namespace mbot::fw {

float LowPass::update(float x, float dt) {
  if (tau_ <= 0.0f) return y_ = x;
  const float a = 1.0f - std::exp(-dt / tau_);
  y_ += a * (x - y_);
  return y_;
}

float Pid::update(float setpoint, float measured, float dt) {
  const float e = setpoint - measured;
  const float band = g_.integral_band * absf(setpoint);
  const float limit = band > g_.integral_min_band ? band : g_.integral_min_band;
  if (absf(e) < limit) integral_ += e * dt;
  float d = 0.0f;
  if (primed_ && dt > 0.0f) d = -(measured - prev_meas_) / dt;
  prev_meas_ = measured;
  primed_ = true;
  // Anti-windup: the integral alone may never demand more than the output limit.
  if (g_.ki > 0.0f) {
    const float imax = g_.out_limit / g_.ki;
    integral_ = clampf(integral_, -imax, imax);
  }
  return clampf(g_.kp * e + g_.ki * integral_ + g_.kd * d, -g_.out_limit, g_.out_limit);
}

}  // namespace mbot::fw
