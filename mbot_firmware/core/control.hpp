// Control building blocks of the firmware: first-order low-pass filter, PID with a conditional
// integrator (BotLab report, Sec. II.A.2: the integrator runs only while |error| < 5% of the
// setpoint, which removes static error without the overshoot of a plain PI), and the affine
// PWM feed-forward from the motor calibration.
#pragma once

#include <cstdint>

namespace mbot::fw {

inline float clampf(float v, float lo, float hi) { return v < lo ? lo : (v > hi ? hi : v); }
inline float absf(float v) { return v < 0 ? -v : v; }

/// y' = (x - y) / tau, discretised exactly for a constant input over dt.
class LowPass {
 public:
  explicit LowPass(float tau_s = 0.02f) : tau_(tau_s) {}
  float update(float x, float dt);
  void reset(float y = 0.0f) { y_ = y; }
  float value() const { return y_; }

 private:
  float tau_;
  float y_ = 0.0f;
};

struct PidGains {
  float kp = 0.0f, ki = 0.0f, kd = 0.0f;
  float out_limit = 1.0f;          ///< |output| <= out_limit
  float integral_band = 0.05f;     ///< integrate only while |e| < band * |setpoint|
  float integral_min_band = 0.0f;  ///< absolute floor of that band (for setpoints near zero)
};

class Pid {
 public:
  explicit Pid(const PidGains& g = {}) : g_(g) {}
  /// Derivative on measurement (no kick on setpoint steps).
  float update(float setpoint, float measured, float dt);
  void reset() { integral_ = 0.0f, prev_meas_ = 0.0f, primed_ = false; }
  float integral() const { return integral_; }
  const PidGains& gains() const { return g_; }

 private:
  PidGains g_;
  float integral_ = 0.0f;
  float prev_meas_ = 0.0f;
  bool primed_ = false;
};

/// Affine map from wheel speed (rad/s) to PWM duty, separate for each wheel and direction:
/// duty = slope * omega + intercept (the BotLab report's Table II form).
struct MotorCalibration {
  float slope_pos[2] = {0.070f, 0.070f};
  float intercept_pos[2] = {0.060f, 0.060f};
  float slope_neg[2] = {0.070f, 0.070f};
  float intercept_neg[2] = {-0.060f, -0.060f};
  bool loaded = false;  ///< false: these built-in defaults

  float duty_for(int wheel, float omega) const {
    if (omega > 0.0f) return slope_pos[wheel] * omega + intercept_pos[wheel];
    if (omega < 0.0f) return slope_neg[wheel] * omega + intercept_neg[wheel];
    return 0.0f;
  }
};

}  // namespace mbot::fw
