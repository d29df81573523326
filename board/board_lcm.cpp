// The board link on the bus (board_lcm.hpp).
#include "board/board_lcm.hpp"

#include <algorithm>

namespace mbot::board {

mbot_lcm_msgs::mbot_encoder_t to_lcm(const WheelTicks& t, int64_t utime) {
  mbot_lcm_msgs::mbot_encoder_t m{};
  m.utime = utime;
  m.leftticks = t.ticks[0], m.rightticks = t.ticks[1];
  auto small = [](int32_t d) { return static_cast<int16_t>(std::clamp(d, -32768, 32767)); };
  m.left_delta = small(t.delta[0]), m.right_delta = small(t.delta[1]);
  return m;
}

mbot_lcm_msgs::odometry_t to_lcm(const Pose2D& p, int64_t utime) {
  mbot_lcm_msgs::odometry_t m{};
  m.utime = utime;
  m.x = p.x, m.y = p.y, m.theta = p.theta;
  return m;
}

mbot_lcm_msgs::mbot_imu_t to_lcm(const Imu& i, int64_t utime) {
  mbot_lcm_msgs::mbot_imu_t m{};
  m.utime = utime;
  for (int k = 0; k < 3; ++k) {
    m.gyro[k] = i.gyro[k], m.accel[k] = i.accel[k], m.mag[k] = i.mag[k];
    m.tb_angles[k] = i.angles_rpy[k];
  }
  m.temp = i.temp;
  return m;
}

BoardBridge::BoardBridge(Bus& bus, const ChannelNames& name, BoardLink& link,
                         const fw::FirmwareConfig& cfg, bool pwm)
    : bus_(bus),
      name_(name),
      link_(link),
      pwm_(pwm),
      loop_(cfg, link.options().pwm_hold_periods),
      ticks_(bus, name) {}

std::vector<uint8_t> BoardBridge::publish(const Readings& r, std::optional<int64_t> tick,
                                          int64_t host_us) {
  std::vector<uint8_t> send;
  for (const auto& m : r.imu) {
    loop_.imu(imu_sample(m));
    bus_.publish(name_("MBOT_IMU"), to_lcm(m, tick.value_or(m.utime)));
  }
  if (!pwm_)
    for (const auto& p : r.odometry) {
      last_odom_ = to_lcm(p, tick.value_or(p.utime));
      bus_.publish(name_("ODOMETRY"), last_odom_);
    }
  for (const auto& e : r.encoders) {
    const int64_t t = tick.value_or(e.utime);
    if (pwm_) {  // the wheel loops, here, in the board's time
      loop_.reading(e, t, host_us);
      if (tick) {
        const auto f = loop_step(host_us);
        send.insert(send.end(), f.begin(), f.end());
      }
    }
    last_enc_ = to_lcm(e, t);
    bus_.publish(name_("MBOT_ENCODERS"), last_enc_);
  }
  return send;
}

std::vector<uint8_t> BoardBridge::loop_step(int64_t host_us) {
  const auto s = loop_.step(host_us);
  if (!s) return {};
  if (s->out) last_odom_ = ticks_.publish(loop_.core(), *s->out, s->board_us);
  return link_.pwm(s->duty[0], s->duty[1], host_us);
}

void BoardBridge::publish_held(int64_t tick) {
  last_odom_.utime = last_enc_.utime = tick;
  last_enc_.left_delta = last_enc_.right_delta = 0;
  bus_.publish(name_("ODOMETRY"), last_odom_);
  bus_.publish(name_("MBOT_ENCODERS"), last_enc_);
}

std::vector<uint8_t> BoardBridge::command(float v, float w, int64_t host_us) {
  if (!pwm_) return link_.velocity(v, w, host_us);
  loop_.command(v, w);
  return {};
}

std::vector<uint8_t> BoardBridge::reset_odometry(float x, float y, float theta, int64_t host_us) {
  if (!pwm_) return link_.reset_odometry(x, y, theta, host_us);
  loop_.core().odometry().reset({x, y, theta});
  return {};
}

std::vector<uint8_t> BoardBridge::stop(int64_t host_us) {
  return pwm_ ? link_.pwm(0, 0, host_us) : link_.velocity(0, 0, host_us);
}

}  // namespace mbot::board
