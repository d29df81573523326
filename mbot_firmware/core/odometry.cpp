// Encoder dead reckoning with gyro-fused heading.
#include "mbot_firmware/core/odometry.hpp"

#include <cmath>

namespace mbot::fw {

namespace {
constexpr float kPiF = 3.14159265358979f;
}

float wrap_pi(float a) {
  while (a > kPiF) a -= 2.0f * kPiF;
  while (a <= -kPiF) a += 2.0f * kPiF;
  return a;
}

float Odometry::wheel_arc(int wheel, int32_t dticks) const {
  return 2.0f * kPiF * g_.wheel_radius[wheel] * static_cast<float>(dticks) / g_.ticks_per_rev;
}

void Odometry::reset(const PoseF& p) {
  enc_ = p;
  fused_ = p;
}

void Odometry::update(int32_t dl, int32_t dr, float gyro_z, bool gyro_valid, float dt) {
  const float sl = wheel_arc(0, dl), sr = wheel_arc(1, dr);
  const float ds = 0.5f * (sl + sr);
  const float dth_enc = (sr - sl) / g_.track;

  // Encoder-only: midpoint integration.
  const float mid = enc_.theta + 0.5f * dth_enc;
  enc_.x += ds * std::cos(mid);
  enc_.y += ds * std::sin(mid);
  enc_.theta = wrap_pi(enc_.theta + dth_enc);

  // Fused: gyro heading, bias tracked while still.
  // Still: no ticks on either wheel and a gyro rate near the bias. A slowly turning robot can
  // go a while without a tick, but the gyro still sees the turn.
  const bool quiet_gyro =
      !gyro_valid || (gyro_z - bias_ < o_.still_gyro_rate && bias_ - gyro_z < o_.still_gyro_rate);
  if (dl == 0 && dr == 0 && quiet_gyro)
    still_for_ += dt;
  else
    still_for_ = 0.0f;
  float dth = dth_enc;
  if (gyro_valid) {
    if (still()) {
      // Running mean over the first bias_tau_s of stillness, then an exponential average, so the
      // start-up estimate converges quickly and later ones track slow drift.
      still_total_ += dt;
      const float tau = still_total_ < o_.bias_tau_s ? still_total_ : o_.bias_tau_s;
      const float a = dt / (tau + dt);
      bias_ += a * (gyro_z - bias_);
      dth = 0.0f;  // zero-velocity update: heading cannot change while both wheels are still
    } else {
      dth = gyro_rate(gyro_z) * dt;
    }
  }
  const float fmid = fused_.theta + 0.5f * dth;
  fused_.x += ds * std::cos(fmid);
  fused_.y += ds * std::sin(fmid);
  fused_.theta = wrap_pi(fused_.theta + dth);
}

}  // namespace mbot::fw
