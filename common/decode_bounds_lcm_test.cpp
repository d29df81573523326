// The generated decoders refuse counts that the message's bytes cannot hold, before allocating
// (lcmtypes/bound_decoders.cmake).
#include <gtest/gtest.h>

#include <cstring>
#include <mbot_lcm_msgs/lidar_t.hpp>
#include <mbot_lcm_msgs/mission_status_t.hpp>
#include <mbot_lcm_msgs/particles_t.hpp>
#include <vector>

namespace {

std::vector<uint8_t> encode_lidar(int32_t claimed) {
  mbot_lcm_msgs::lidar_t m{};
  m.utime = 1;
  m.num_ranges = 2;
  m.ranges = {1, 2};
  m.thetas = {0, 0.1f};
  m.times = {1, 2};
  m.intensities = {0, 0};
  std::vector<uint8_t> buf(static_cast<size_t>(m.getEncodedSize()));
  m.encode(buf.data(), 0, static_cast<int>(buf.size()));
  // num_ranges sits after the 8-byte hash and the 8-byte utime, big-endian
  for (int i = 0; i < 4; ++i)
    buf[16 + i] = static_cast<uint8_t>(static_cast<uint32_t>(claimed) >> (24 - 8 * i));
  return buf;
}

TEST(DecodeBounds, HonestMessageDecodes) {
  const auto buf = encode_lidar(2);
  mbot_lcm_msgs::lidar_t m{};
  ASSERT_GT(m.decode(buf.data(), 0, static_cast<int>(buf.size())), 0);
  EXPECT_EQ(m.ranges.size(), 2u);
}

TEST(DecodeBounds, HugeCountIsRefusedNotAllocated) {
  const auto buf = encode_lidar(0x7fffffff);  // 2^31 - 1 ranges in a 70-byte message
  mbot_lcm_msgs::lidar_t m{};
  EXPECT_LT(m.decode(buf.data(), 0, static_cast<int>(buf.size())), 0);
  EXPECT_LT(m.ranges.capacity(), 1000u);
}

TEST(DecodeBounds, NegativeCountIsRefused) {
  const auto buf = encode_lidar(-5);
  mbot_lcm_msgs::lidar_t m{};
  EXPECT_LT(m.decode(buf.data(), 0, static_cast<int>(buf.size())), 0);
}

TEST(DecodeBounds, StructArrayCountIsBounded) {
  mbot_lcm_msgs::particles_t p{};
  p.num_particles = 0;
  std::vector<uint8_t> buf(static_cast<size_t>(p.getEncodedSize()));
  p.encode(buf.data(), 0, static_cast<int>(buf.size()));
  // the count is the last 4 bytes of an empty particles_t: claim 10^9 particles
  const uint32_t n = 1000000000u;
  for (int i = 0; i < 4; ++i) buf[buf.size() - 4 + i] = static_cast<uint8_t>(n >> (24 - 8 * i));
  mbot_lcm_msgs::particles_t q{};
  EXPECT_LT(q.decode(buf.data(), 0, static_cast<int>(buf.size())), 0);
}

TEST(DecodeBounds, StringLengthBelowOneIsRefused) {
  mbot_lcm_msgs::mission_status_t s{};
  s.task = "t";
  std::vector<uint8_t> buf(static_cast<size_t>(s.getEncodedSize()));
  s.encode(buf.data(), 0, static_cast<int>(buf.size()));
  mbot_lcm_msgs::mission_status_t ok{};
  ASSERT_GT(ok.decode(buf.data(), 0, static_cast<int>(buf.size())), 0);
  // find the task string's length (00 00 00 02 't' 00) and make it 0, then -1
  for (int32_t bad : {0, -1}) {
    auto b = buf;
    for (size_t i = 8; i + 6 <= b.size(); ++i) {
      if (b[i] == 0 && b[i + 1] == 0 && b[i + 2] == 0 && b[i + 3] == 2 && b[i + 4] == 't') {
        for (int k = 0; k < 4; ++k)
          b[i + k] = static_cast<uint8_t>(static_cast<uint32_t>(bad) >> (24 - 8 * k));
        break;
      }
    }
    mbot_lcm_msgs::mission_status_t m{};
    EXPECT_LT(m.decode(b.data(), 0, static_cast<int>(b.size())), 0) << bad;
  }
}

}  // namespace
