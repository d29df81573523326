// The MBot board's serial protocol (board_protocol.hpp).
#include "board/board_protocol.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <stdexcept>

namespace mbot::board {

namespace {

// Little-endian field writer and reader over a packed struct's bytes.
class Writer {
 public:
  template <class T>
  Writer& put(T v) {
    uint8_t b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if constexpr (std::endian::native == std::endian::big)
      for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    const size_t at = out.size();
    out.resize(at + sizeof(T));
    std::memcpy(out.data() + at, b, sizeof(T));
    return *this;
  }
  template <class T, size_t N>
  Writer& put(const T (&a)[N]) {
    for (const T& v : a) put(v);
    return *this;
  }
  std::vector<uint8_t> out;
};

class Reader {
 public:
  explicit Reader(std::span<const uint8_t> p) : p_(p) {}
  template <class T>
  Reader& get(T& v) {
    uint8_t b[sizeof(T)];
    std::memcpy(b, p_.data() + at_, sizeof(T));
    if constexpr (std::endian::native == std::endian::big)
      for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    std::memcpy(&v, b, sizeof(T));
    at_ += sizeof(T);
    return *this;
  }
  template <class T, size_t N>
  Reader& get(T (&a)[N]) {
    for (T& v : a) get(v);
    return *this;
  }

 private:
  std::span<const uint8_t> p_;
  size_t at_ = 0;
};

constexpr size_t kTimestampSize = 8, kPoseSize = 20, kTwistSize = 20, kEncodersSize = 48,
                 kImuSize = 76, kMotorSize = 20, kAnalogSize = 32;
constexpr uint8_t kSync = 0xFF, kVersion = 0xFE;
constexpr size_t kHeader = 7;

}  // namespace

size_t payload_size(uint16_t topic) {
  switch (topic) {
    case kTimesync:
      return kTimestampSize;
    case kOdometry:
    case kOdometryReset:
      return kPoseSize;
    case kVelCmd:
    case kVel:
      return kTwistSize;
    case kImu:
      return kImuSize;
    case kEncoders:
    case kEncodersReset:
      return kEncodersSize;
    case kAnalogIn:
      return kAnalogSize;
    case kMotorPwmCmd:
    case kMotorVelCmd:
    case kMotorVel:
    case kMotorPwm:
      return kMotorSize;
    default:
      return 0;
  }
}

bool known_topic(uint16_t topic) { return payload_size(topic) != 0; }

std::vector<uint8_t> encode(const Timestamp& m) { return Writer().put(m.utime).out; }
std::vector<uint8_t> encode(const Pose2D& m) {
  return Writer().put(m.utime).put(m.x).put(m.y).put(m.theta).out;
}
std::vector<uint8_t> encode(const Twist2D& m) {
  return Writer().put(m.utime).put(m.vx).put(m.vy).put(m.wz).out;
}
std::vector<uint8_t> encode(const Encoders& m) {
  return Writer().put(m.utime).put(m.ticks).put(m.delta_ticks).put(m.delta_time).out;
}
std::vector<uint8_t> encode(const Imu& m) {
  return Writer()
      .put(m.utime)
      .put(m.gyro)
      .put(m.accel)
      .put(m.mag)
      .put(m.angles_rpy)
      .put(m.angles_quat)
      .put(m.temp)
      .out;
}
std::vector<uint8_t> encode(const MotorVel& m) { return Writer().put(m.utime).put(m.velocity).out; }
std::vector<uint8_t> encode(const Analog& m) {
  return Writer().put(m.utime).put(m.raw).put(m.volts).out;
}

bool decode(std::span<const uint8_t> p, Timestamp& m) {
  if (p.size() != kTimestampSize) return false;
  Reader(p).get(m.utime);
  return true;
}
bool decode(std::span<const uint8_t> p, Pose2D& m) {
  if (p.size() != kPoseSize) return false;
  Reader(p).get(m.utime).get(m.x).get(m.y).get(m.theta);
  return true;
}
bool decode(std::span<const uint8_t> p, Twist2D& m) {
  if (p.size() != kTwistSize) return false;
  Reader(p).get(m.utime).get(m.vx).get(m.vy).get(m.wz);
  return true;
}
bool decode(std::span<const uint8_t> p, Encoders& m) {
  if (p.size() != kEncodersSize) return false;
  Reader(p).get(m.utime).get(m.ticks).get(m.delta_ticks).get(m.delta_time);
  return true;
}
bool decode(std::span<const uint8_t> p, Imu& m) {
  if (p.size() != kImuSize) return false;
  Reader(p)
      .get(m.utime)
      .get(m.gyro)
      .get(m.accel)
      .get(m.mag)
      .get(m.angles_rpy)
      .get(m.angles_quat)
      .get(m.temp);
  return true;
}
bool decode(std::span<const uint8_t> p, MotorVel& m) {
  if (p.size() != kMotorSize) return false;
  Reader(p).get(m.utime).get(m.velocity);
  return true;
}
bool decode(std::span<const uint8_t> p, Analog& m) {
  if (p.size() != kAnalogSize) return false;
  Reader(p).get(m.utime).get(m.raw).get(m.volts);
  return true;
}

uint8_t checksum(std::span<const uint8_t> bytes) {
  int sum = 0;
  for (uint8_t b : bytes) sum += b;
  return static_cast<uint8_t>(255 - (sum % 256));
}

std::vector<uint8_t> frame(uint16_t topic, std::span<const uint8_t> payload) {
  if (payload.size() > kMaxPayload)
    throw std::invalid_argument("board frame: a payload of " + std::to_string(payload.size()) +
                                " bytes (at most " + std::to_string(kMaxPayload) + ")");
  // The firmware writes len % 255 and topic % 255 as the low bytes; equal to the plain low byte
  // for every value below 255, which is all the protocol uses (lengths are bounded above).
  const auto len = static_cast<uint16_t>(payload.size());
  std::vector<uint8_t> f(kHeader + payload.size() + 1);
  f[0] = kSync, f[1] = kVersion;
  f[2] = static_cast<uint8_t>(len & 0xFF), f[3] = static_cast<uint8_t>(len >> 8);
  f[4] = checksum(std::span(f).subspan(2, 2));
  f[5] = static_cast<uint8_t>(topic & 0xFF), f[6] = static_cast<uint8_t>(topic >> 8);
  std::copy(payload.begin(), payload.end(), f.begin() + kHeader);
  f.back() = checksum(std::span(f).subspan(5, payload.size() + 2));
  return f;
}

std::vector<Frame> FrameParser::feed(std::span<const uint8_t> bytes) {
  buf_.insert(buf_.end(), bytes.begin(), bytes.end());
  std::vector<Frame> out;
  size_t at = 0;
  auto skip = [&](size_t n) {
    at += n;
    stats_.skipped_bytes += static_cast<int64_t>(n);
  };
  while (at < buf_.size()) {
    if (buf_[at] != kSync) {
      skip(1);
      continue;
    }
    if (buf_.size() - at < kHeader) break;
    const uint8_t* h = buf_.data() + at;
    const size_t len = h[2] | (h[3] << 8);
    if (h[1] != kVersion || h[4] != checksum(std::span(h + 2, 2)) || len > kMaxPayload) {
      if (h[1] == kVersion) ++stats_.bad_checksums;
      skip(1);  // a false sync: look for the next FF
      continue;
    }
    if (buf_.size() - at < kHeader + len + 1) break;
    const auto body = std::span(buf_).subspan(at + 5, len + 2);
    if (buf_[at + kHeader + len] != checksum(body)) {
      ++stats_.bad_checksums;
      skip(1);
      continue;
    }
    const uint16_t topic = static_cast<uint16_t>(h[5] | (h[6] << 8));
    if (!known_topic(topic))
      ++stats_.unknown_topics;
    else if (payload_size(topic) != len)
      ++stats_.wrong_sizes;
    else {
      ++stats_.frames;
      out.push_back({topic, std::vector<uint8_t>(body.begin() + 2, body.begin() + 2 + len)});
    }
    at += kHeader + len + 1;
  }
  buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(at));
  return out;
}

}  // namespace mbot::board
