// The MBot control board's serial protocol, wire-compatible with the MBot project's
// mbot_lcm_serial bridge and Pico firmware (docs/research/robot-protocols.md §1; matched against
// mbot_lcm_base @6f96b3b and mbot_firmware @67686bd, firmware v1.1.0):
//
//   FF FE len_lo len_hi cs(len) topic_lo topic_hi payload... cs(topic, payload)
//   cs(bytes) = 255 - (sum % 256)
//
// Each payload is a packed little-endian C struct of the MBot's LCM type (no LCM fingerprint,
// no big-endian encoding). The frames' topic ids and the structs below are the ones the stock
// firmware registers; a frame with any other id is counted and skipped, never dereferenced.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace mbot::board {

enum Topic : uint16_t {
  kTimesync = 201,       ///< host -> board: timestamp_t; the board's clock and its watchdog
  kOdometry = 210,       ///< board -> host: pose2D_t
  kOdometryReset = 211,  ///< host -> board: pose2D_t
  kVelCmd = 214,         ///< host -> board: twist2D_t (body velocity)
  kImu = 220,            ///< board -> host: mbot_imu_t
  kEncoders = 221,       ///< board -> host: mbot_encoders_t
  kEncodersReset = 222,  ///< host -> board: mbot_encoders_t
  kAnalogIn = 223,       ///< board -> host: mbot_analog_t
  kMotorPwmCmd = 230,    ///< host -> board: mbot_motor_pwm_t (raw duty, -1..1)
  kMotorVelCmd = 231,    ///< host -> board: mbot_motor_vel_t (wheel rad/s, open loop)
  kMotorVel = 232,       ///< board -> host: mbot_motor_vel_t (measured)
  kMotorPwm = 233,       ///< board -> host: mbot_motor_pwm_t (applied)
  kVel = 234,            ///< board -> host: twist2D_t (body velocity from the encoders)
};
/// The ids above; false for any other.
bool known_topic(uint16_t topic);
/// The payload size a known topic carries (0 for an unknown one).
size_t payload_size(uint16_t topic);

// The MBot's messages as they are on the wire (field order of their .lcm files).
struct Timestamp {
  int64_t utime = 0;
};
struct Pose2D {
  int64_t utime = 0;
  float x = 0, y = 0, theta = 0;
};
struct Twist2D {
  int64_t utime = 0;
  float vx = 0, vy = 0, wz = 0;
};
struct Encoders {
  int64_t utime = 0;
  int64_t ticks[3] = {0, 0, 0};
  int32_t delta_ticks[3] = {0, 0, 0};
  int32_t delta_time = 0;  ///< us since the previous reading
};
struct Imu {
  int64_t utime = 0;
  float gyro[3] = {0, 0, 0};   ///< rad/s
  float accel[3] = {0, 0, 0};  ///< m/s^2
  float mag[3] = {0, 0, 0};
  float angles_rpy[3] = {0, 0, 0};  ///< roll, pitch, yaw (rad)
  float angles_quat[4] = {1, 0, 0, 0};
  float temp = 0;
};
struct MotorVel {  ///< also mbot_motor_pwm_t (same layout)
  int64_t utime = 0;
  float velocity[3] = {0, 0, 0};
};
struct Analog {
  int64_t utime = 0;
  int16_t raw[4] = {0, 0, 0, 0};
  float volts[4] = {0, 0, 0, 0};
};

std::vector<uint8_t> encode(const Timestamp& m);
std::vector<uint8_t> encode(const Pose2D& m);
std::vector<uint8_t> encode(const Twist2D& m);
std::vector<uint8_t> encode(const Encoders& m);
std::vector<uint8_t> encode(const Imu& m);
std::vector<uint8_t> encode(const MotorVel& m);
std::vector<uint8_t> encode(const Analog& m);
/// False when the payload's size is not the type's.
bool decode(std::span<const uint8_t> p, Timestamp& m);
bool decode(std::span<const uint8_t> p, Pose2D& m);
bool decode(std::span<const uint8_t> p, Twist2D& m);
bool decode(std::span<const uint8_t> p, Encoders& m);
bool decode(std::span<const uint8_t> p, Imu& m);
bool decode(std::span<const uint8_t> p, MotorVel& m);
bool decode(std::span<const uint8_t> p, Analog& m);

uint8_t checksum(std::span<const uint8_t> bytes);
/// One frame; the payload must be shorter than kMaxPayload (std::invalid_argument otherwise).
std::vector<uint8_t> frame(uint16_t topic, std::span<const uint8_t> payload);
inline std::vector<uint8_t> frame(uint16_t topic, const std::vector<uint8_t>& payload) {
  return frame(topic, std::span<const uint8_t>(payload));
}
template <class T>
std::vector<uint8_t> frame(uint16_t topic, const T& msg) {
  return frame(topic, encode(msg));
}

/// The largest payload accepted: the stock firmware's largest is mbot_imu_t (76 bytes); a header
/// claiming more is a false sync (refused before anything is buffered for it).
constexpr size_t kMaxPayload = 254;

struct Frame {
  uint16_t topic = 0;
  std::vector<uint8_t> payload;
};

/// The receive state machine of both ends, byte-stream in, frames out: resynchronises on the next
/// FF after a bad header, a bad checksum, an oversized length or garbage.
class FrameParser {
 public:
  struct Stats {
    int64_t frames = 0;          ///< good frames of a known topic
    int64_t bad_checksums = 0;   ///< header or payload checksum wrong
    int64_t unknown_topics = 0;  ///< good checksum, an id the firmware does not have
    int64_t wrong_sizes = 0;     ///< a known topic with another type's size
    int64_t skipped_bytes = 0;   ///< bytes outside any frame
  };
  /// Appends bytes; returns the complete, valid frames they finished.
  std::vector<Frame> feed(std::span<const uint8_t> bytes);
  const Stats& stats() const { return stats_; }
  /// Bytes held for an unfinished frame.
  size_t pending() const { return buf_.size(); }
  void reset() { buf_.clear(); }

 private:
  std::vector<uint8_t> buf_;
  Stats stats_;
};

}  // namespace mbot::board
