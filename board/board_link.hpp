// The host side of the MBot board link, pure: what to send the board when (timesyncs, commands
// in the board's wire convention) and the board's frames decoded into the robot's convention
// (forward positive on both wheels). The port, the clock and the bus are the board_link
// process's; this takes the bytes and the time and gives bytes and readings back.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "board/board_protocol.hpp"
#include "common/settings.hpp"
#include "mbot_firmware/core/hal.hpp"

namespace mbot::board {

struct LinkOptions {
  std::string port = "/dev/mbot_lcm";  ///< the board's protocol port (the MBot's udev name)
  std::string mode = "velocity";       ///< velocity: the board's loop; pwm: ours, on the host
  double timesync_hz = 10.0;  ///< timesyncs keep the board's watchdog fed (the stock bridge: 1)
  double silent_s = 0.3;      ///< no frame from the board this long: the link counts as down
  double reopen_s = 0.5;      ///< how often a missing port is tried again
  /// LIDAR silent this long (once heard): the robot is held (zero commands) until it is back;
  /// 0: never.
  double lidar_timeout_s = 0.3;
  /// No MBOT_MOTOR_COMMAND this long after a moving one: a zero command goes to the board (the
  /// stock firmware drives its last command for as long as timesyncs come); 0: never.
  double command_timeout_s = 0.5;
  /// The sign of each wheel's ticks, speed and duty on the wire against ours (forward
  /// positive): the MBot Classic's right motor is mirrored.
  int left_sign = 1, right_sign = -1;
  /// pwm mode: control periods the host's wheel loop goes on with its last duty while no new
  /// reading has come (the serial link passes readings on late); then it stops the wheels.
  int pwm_hold_periods = 3;
};
settings::Fields link_fields(LinkOptions& o);

/// One encoder reading in the robot's convention.
struct WheelTicks {
  int64_t utime = 0;
  int64_t ticks[2] = {0, 0};
  int32_t delta[2] = {0, 0};
  int32_t dt_us = 0;
};

struct Readings {
  std::vector<WheelTicks> encoders;
  std::vector<Pose2D> odometry;
  std::vector<Imu> imu;
  std::vector<Twist2D> velocity;
  std::vector<MotorVel> wheel_speeds;  ///< rad/s, robot convention
  std::vector<MotorVel> duty;          ///< applied, robot convention
  std::vector<Analog> analog;
  size_t frames() const {
    return encoders.size() + odometry.size() + imu.size() + velocity.size() + wheel_speeds.size() +
           duty.size() + analog.size();
  }
};

/// The board's IMU reading as the firmware core takes it.
fw::ImuSample imu_sample(const Imu& m);

/// The q-quantile of a sorted sample, the sample at floor(q * (n - 1)) (n > 0).
double sorted_quantile(const std::vector<double>& sorted, double q);

/// Periods of a loop from the times it ran (us): how far each strays from the loop's own
/// (median) period.
class LoopTiming {
 public:
  void ran_at(int64_t t_us);
  struct Summary {
    int64_t periods = 0;
    double mean_us = 0, median_us = 0, jitter_p50_us = 0, jitter_p99_us = 0, jitter_max_us = 0;
  };
  /// Jitter: |period - median period|.
  Summary summary() const;

 private:
  int64_t last_us_ = -1;
  std::vector<double> periods_;
};

class BoardLink {
 public:
  explicit BoardLink(const LinkOptions& o = {}) : o_(o) {}
  /// The port was (re)opened at now_us: a timesync goes out at the next poll.
  void restart();
  /// Bytes from the board, received at host time now_us.
  Readings receive(std::span<const uint8_t> bytes, int64_t now_us);
  /// What is due by now_us (a timesync, stamped now_us: the board's clock becomes the host's).
  std::vector<uint8_t> poll(int64_t now_us);
  /// A timesync now, whatever the schedule (lockstep: one per tick, the tick's end marker).
  std::vector<uint8_t> timesync(int64_t now_us);
  std::vector<uint8_t> velocity(float v, float w, int64_t utime) const;
  /// Duty per wheel in [-1, 1], forward positive (the host's wheel loops).
  std::vector<uint8_t> pwm(float left, float right, int64_t utime) const;
  std::vector<uint8_t> reset_odometry(float x, float y, float theta, int64_t utime) const;
  /// A frame from the board within silent_s of now_us.
  bool up(int64_t now_us) const;
  /// Changes of up() since the last call ("board link up", "silent for 0.3 s"), for the log.
  std::vector<std::string> news(int64_t now_us);
  const FrameParser::Stats& stats() const { return parser_.stats(); }
  const LinkOptions& options() const { return o_; }

 private:
  int sign(int wheel) const { return wheel == 0 ? o_.left_sign : o_.right_sign; }
  LinkOptions o_;
  FrameParser parser_;
  int64_t next_sync_us_ = -1, last_frame_us_ = -1;
  bool was_up_ = false;
};

}  // namespace mbot::board
