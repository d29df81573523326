// The MBot board emulator (board_emulator.hpp).
#include "board/board_emulator.hpp"

namespace mbot::board {

namespace {
constexpr float kRight = -1.0f;  // the right wheel's sign on the wire (mirrored motor)
}

BoardEmulator::BoardEmulator(const fw::FirmwareConfig& cfg, const EmulatorOptions& o)
    : fw_(cfg), o_(o) {}

std::vector<BoardEmulator::Received> BoardEmulator::receive(std::span<const uint8_t> bytes,
                                                            fw::Hal& hal) {
  std::vector<Received> got;
  for (const auto& f : parser_.feed(bytes)) {
    Timestamp ts;  // every message starts with its utime
    decode(std::span(f.payload).first(8), ts);
    apply(f, hal);
    got.push_back({f.topic, ts.utime});
  }
  return got;
}

void BoardEmulator::apply(const Frame& f, fw::Hal& hal) {
  const int64_t now = hal.micros();
  switch (f.topic) {
    case kTimesync: {
      Timestamp m;
      decode(f.payload, m);
      offset_us_ = m.utime - now;
      synced_ = comms_ok_ = true;
      break;
    }
    case kVelCmd: {
      Twist2D m;
      decode(f.payload, m);
      fw_.set_command(m.vx, m.wz, now);
      mode_ = DriveMode::kVelocity;
      break;
    }
    case kMotorVelCmd: {  // wheel speeds: as the body velocity they make, in our closed loop
      MotorVel m;
      decode(f.payload, m);
      const auto& g = fw_.config().geometry;
      const float wl = m.velocity[0], wr = kRight * m.velocity[1];
      fw_.set_command((wl * g.wheel_radius[0] + wr * g.wheel_radius[1]) / 2,
                      (wr * g.wheel_radius[1] - wl * g.wheel_radius[0]) / g.track, now);
      mode_ = DriveMode::kVelocity;
      break;
    }
    case kMotorPwmCmd: {
      MotorVel m;
      decode(f.payload, m);
      host_duty_[0] = fw::clampf(m.velocity[0], -1, 1);
      host_duty_[1] = fw::clampf(kRight * m.velocity[1], -1, 1);
      if (host_duty_[0] != host_duty_[0]) host_duty_[0] = 0;  // NaN
      if (host_duty_[1] != host_duty_[1]) host_duty_[1] = 0;
      mode_ = DriveMode::kPwm;
      if (comms_ok_) hal.set_pwm(host_duty_[0], host_duty_[1]);
      break;
    }
    case kOdometryReset: {
      Pose2D m;
      decode(f.payload, m);
      fw_.odometry().reset({m.x, m.y, m.theta});
      break;
    }
    case kEncodersReset: {
      Encoders m;
      decode(f.payload, m);
      tick_offset_[0] = m.ticks[0] - hal.encoder_ticks(0);
      tick_offset_[1] = static_cast<int64_t>(kRight) * m.ticks[1] - hal.encoder_ticks(1);
      break;
    }
    default:
      return;  // a board -> host topic sent to the board: ignored, as the firmware does
  }
  if (synced_) {
    last_host_us_ = now;
    comms_ok_ = true;
  }
}

std::vector<uint8_t> BoardEmulator::tick(fw::Hal& hal) {
  const int64_t now = hal.micros();
  fw::FirmwareInputs in;
  in.now_us = now;
  for (int w = 0; w < 2; ++w) in.ticks[w] = hal.encoder_ticks(w) + tick_offset_[w];
  in.imu = hal.read_imu();
  const auto out = fw_.step(in);
  if (comms_ok_ && (now - last_host_us_) * 1e-6 > o_.comms_timeout_s) comms_ok_ = false;
  float duty[2] = {0, 0};
  if (comms_ok_) {
    for (int w = 0; w < 2; ++w) duty[w] = mode_ == DriveMode::kPwm ? host_duty_[w] : out.pwm[w];
  }
  hal.set_pwm(duty[0], duty[1]);
  const int64_t dt = last_tick_us_ < 0 ? 0 : now - last_tick_us_;
  last_tick_us_ = now;
  if (!comms_ok_) {
    last_ticks_[0] = in.ticks[0], last_ticks_[1] = in.ticks[1];
    return {};
  }
  auto bytes = frames(out, in.imu, duty, now);
  Encoders e;
  e.utime = now + offset_us_;
  for (int w = 0; w < 2; ++w) {
    const int64_t sign = w == 1 ? static_cast<int64_t>(kRight) : 1;
    e.ticks[w] = sign * in.ticks[w];
    e.delta_ticks[w] = static_cast<int32_t>(sign * (in.ticks[w] - last_ticks_[w]));
    last_ticks_[w] = in.ticks[w];
  }
  e.delta_time = static_cast<int32_t>(dt);
  const auto enc = frame(kEncoders, e);
  bytes.insert(bytes.begin(), enc.begin(), enc.end());  // the firmware's order: encoders first
  return bytes;
}

std::vector<uint8_t> BoardEmulator::frames(const fw::FirmwareOutputs& out, const fw::ImuSample& imu,
                                           const float duty[2], int64_t now_us) {
  const int64_t t = now_us + offset_us_;
  std::vector<uint8_t> b;
  auto add = [&b](const std::vector<uint8_t>& f) { b.insert(b.end(), f.begin(), f.end()); };
  const auto& p = fw_.odometry().pose();
  add(frame(kOdometry, Pose2D{t, p.x, p.y, p.theta}));
  Imu m;
  m.utime = t;
  m.gyro[2] = imu.gyro_z, m.accel[0] = imu.accel_x, m.accel[1] = imu.accel_y;
  add(frame(kImu, m));
  add(frame(kVel, Twist2D{t, out.v_meas, 0, out.w_meas}));
  MotorVel v;
  v.utime = t, v.velocity[0] = out.wheel_meas[0], v.velocity[1] = kRight * out.wheel_meas[1];
  add(frame(kMotorVel, v));
  Analog a;
  a.utime = t, a.volts[3] = o_.battery_v;
  add(frame(kAnalogIn, a));
  MotorVel d;
  d.utime = t, d.velocity[0] = duty[0], d.velocity[1] = kRight * duty[1];
  add(frame(kMotorPwm, d));
  return b;
}

}  // namespace mbot::board
