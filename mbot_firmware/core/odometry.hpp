// Dead-reckoning odometry from wheel encoder ticks, with the gyro fused for heading.
//
// Encoder-only odometry integrates the wheel arc lengths (differential-drive kinematics); its
// heading drifts with wheel-radius mismatch, scrub in turns and slip. The fused estimate takes
// heading increments from the bias-corrected gyro instead (the BotLab report replaced the odometry
// heading with the IMU's outright and saw gains only at high speed, because an uncorrected gyro
// bias integrates into heading drift). Here the bias is estimated whenever the wheels are still
// (zero-velocity update) and heading is then held, so the gyro's error is only its noise.
#pragma once

#include <cstdint>

namespace mbot::fw {

struct RobotGeometry {
  float wheel_radius[2] = {0.042f, 0.042f};  ///< m, left and right
  float track = 0.16f;                       ///< m, distance between the wheel contact points
  float ticks_per_rev = 1632.0f;             ///< encoder ticks per wheel revolution
};

struct PoseF {
  float x = 0.0f, y = 0.0f, theta = 0.0f;
};

struct OdometryOptions {
  bool fuse_gyro = true;
  float still_time_s = 0.25f;  ///< no ticks (and a quiet gyro) this long counts as standing still
  float still_gyro_rate = 0.03f;  ///< rad/s: |gyro - bias| below this counts as quiet
  float bias_tau_s = 2.0f;        ///< time constant of the bias estimate while still
  float initial_bias = 0.0f;      ///< rad/s, e.g. from a start-up calibration
  float gyro_scale = 1.0f;        ///< the gyro's rate / the true rate (a calibration; 1 = none)
};

class Odometry {
 public:
  explicit Odometry(const RobotGeometry& g = {}, const OdometryOptions& o = {}) : g_(g), o_(o) {
    bias_ = o.initial_bias;
  }
  /// Wheel tick increments since the last call, the gyro rate (rad/s, CCW+) and the time step.
  void update(int32_t dticks_left, int32_t dticks_right, float gyro_z, bool gyro_valid, float dt);
  void reset(const PoseF& p = {});

  const PoseF& encoder_pose() const { return enc_; }
  const PoseF& fused_pose() const { return fused_; }
  /// The pose the firmware publishes: fused when fuse_gyro, else encoder-only.
  const PoseF& pose() const { return o_.fuse_gyro ? fused_ : enc_; }
  float gyro_bias() const { return bias_; }
  /// A gyro reading as a true rate: bias removed, scale divided out.
  float gyro_rate(float gyro_z) const { return (gyro_z - bias_) / o_.gyro_scale; }
  bool still() const { return still_for_ >= o_.still_time_s; }
  float wheel_arc(int wheel, int32_t dticks) const;

 private:
  RobotGeometry g_;
  OdometryOptions o_;
  PoseF enc_, fused_;
  float bias_ = 0.0f;
  float still_for_ = 0.0f;
  float still_total_ = 0.0f;
};

float wrap_pi(float a);

}  // namespace mbot::fw
