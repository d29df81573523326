// The host side of the MBot board link (board_link.hpp).
#include "board/board_link.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace mbot::board {

settings::Fields link_fields(LinkOptions& o) {
  settings::Fields f;
  f.text("port", o.port, "--port", "the board's serial port (/dev/mbot_lcm on an MBot)")
      .choice("mode", "--mode",
              "velocity (the board closes the wheel loops) or pwm (our firmware core on the host "
              "closes them and sends raw duty)",
              {{"velocity", "pwm"},
               [&o] { return o.mode; },
               [&o](const std::string& s) { o.mode = s; }})
      .num("timesync_hz", o.timesync_hz, "--timesync-hz", "timesyncs per second to the board", 1,
           100)
      .num("silent_s", o.silent_s, "", "s without a frame before the link counts as down", 0.02, 10)
      .num("reopen_s", o.reopen_s, "", "s between tries to open a missing port", 0.05, 10)
      .num("lidar_timeout_s", o.lidar_timeout_s, "--lidar-timeout",
           "s of LIDAR silence (once heard) after which the robot is held still; 0: never", 0, 60)
      .num("command_timeout_s", o.command_timeout_s, "--command-timeout",
           "s without MBOT_MOTOR_COMMAND after which the board is sent a stop; 0: never", 0, 60)
      .num("left_sign", o.left_sign, "", "the left wheel's sign on the wire (1 or -1)", -1, 1)
      .num("right_sign", o.right_sign, "", "the right wheel's sign on the wire (-1: mirrored)", -1,
           1)
      .num("pwm_hold_periods", o.pwm_hold_periods, "",
           "pwm mode: control periods the wheel loop keeps its duty without a new reading, then "
           "stops the wheels",
           0, 100);
  return f;
}

fw::ImuSample imu_sample(const Imu& m) {
  fw::ImuSample s;
  s.gyro_z = m.gyro[2], s.accel_x = m.accel[0], s.accel_y = m.accel[1];
  s.valid = std::isfinite(m.gyro[2]) && std::isfinite(m.accel[0]) && std::isfinite(m.accel[1]);
  if (!s.valid) s = {};
  return s;
}

double sorted_quantile(const std::vector<double>& sorted, double q) {
  return sorted[static_cast<size_t>(q * static_cast<double>(sorted.size() - 1))];
}

void LoopTiming::ran_at(int64_t t_us) {
  if (last_us_ >= 0) periods_.push_back(static_cast<double>(t_us - last_us_));
  last_us_ = t_us;
}

LoopTiming::Summary LoopTiming::summary() const {
  Summary s;
  s.periods = static_cast<int64_t>(periods_.size());
  if (periods_.empty()) return s;
  std::vector<double> sorted = periods_, j;
  std::sort(sorted.begin(), sorted.end());
  s.median_us = sorted[sorted.size() / 2];
  for (double p : periods_) s.mean_us += p / static_cast<double>(periods_.size());
  for (double p : periods_) j.push_back(std::abs(p - s.median_us));
  std::sort(j.begin(), j.end());
  s.jitter_p50_us = sorted_quantile(j, 0.5), s.jitter_p99_us = sorted_quantile(j, 0.99);
  s.jitter_max_us = j.back();
  return s;
}

void BoardLink::restart() {
  parser_.reset();
  next_sync_us_ = -1;
}

Readings BoardLink::receive(std::span<const uint8_t> bytes, int64_t now_us) {
  Readings r;
  for (const auto& f : parser_.feed(bytes)) {
    last_frame_us_ = now_us;
    switch (f.topic) {
      case kEncoders: {
        Encoders e;
        if (!decode(f.payload, e)) break;
        WheelTicks t;
        t.utime = e.utime, t.dt_us = e.delta_time;
        for (int w = 0; w < 2; ++w) {
          t.ticks[w] = sign(w) * e.ticks[w];
          t.delta[w] = sign(w) * e.delta_ticks[w];
        }
        r.encoders.push_back(t);
        break;
      }
      case kOdometry:
        decode(f.payload, r.odometry.emplace_back());
        break;
      case kImu:
        decode(f.payload, r.imu.emplace_back());
        break;
      case kVel:
        decode(f.payload, r.velocity.emplace_back());
        break;
      case kMotorVel:
      case kMotorPwm: {
        MotorVel m;
        decode(f.payload, m);
        m.velocity[0] *= static_cast<float>(sign(0));
        m.velocity[1] *= static_cast<float>(sign(1));
        (f.topic == kMotorVel ? r.wheel_speeds : r.duty).push_back(m);
        break;
      }
      case kAnalogIn:
        decode(f.payload, r.analog.emplace_back());
        break;
      default:
        break;  // host -> board topics echoed back: nothing to read
    }
  }
  return r;
}

std::vector<uint8_t> BoardLink::poll(int64_t now_us) {
  if (next_sync_us_ >= 0 && now_us < next_sync_us_) return {};
  return timesync(now_us);
}

std::vector<uint8_t> BoardLink::timesync(int64_t now_us) {
  next_sync_us_ = now_us + static_cast<int64_t>(1e6 / o_.timesync_hz);
  return frame(kTimesync, Timestamp{now_us});
}

std::vector<uint8_t> BoardLink::velocity(float v, float w, int64_t utime) const {
  return frame(kVelCmd, Twist2D{utime, v, 0.0f, w});
}

std::vector<uint8_t> BoardLink::pwm(float left, float right, int64_t utime) const {
  MotorVel m;
  m.utime = utime;
  m.velocity[0] = static_cast<float>(sign(0)) * left;
  m.velocity[1] = static_cast<float>(sign(1)) * right;
  return frame(kMotorPwmCmd, m);
}

std::vector<uint8_t> BoardLink::reset_odometry(float x, float y, float theta, int64_t utime) const {
  return frame(kOdometryReset, Pose2D{utime, x, y, theta});
}

bool BoardLink::up(int64_t now_us) const {
  return last_frame_us_ >= 0 && (now_us - last_frame_us_) * 1e-6 <= o_.silent_s;
}

std::vector<std::string> BoardLink::news(int64_t now_us) {
  const bool u = up(now_us);
  if (u == was_up_) return {};
  was_up_ = u;
  if (u) return {"board link up"};
  return {
      fmt::format("the board has been silent for {:.2f} s (unplugged, off, or its firmware "
                  "waiting for a timesync)",
                  (now_us - last_frame_us_) * 1e-6)};
}

}  // namespace mbot::board
