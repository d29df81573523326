// The board protocol against the frames of docs/research/robot-protocols.md §1.6 (computed with
// the MBot's own checksum and encoder), the MBot's struct sizes, and garbage, truncation and
// corruption.
#include "board/board_protocol.hpp"

#include <gtest/gtest.h>

#include <random>

namespace mbot::board {
namespace {

using Bytes = std::vector<uint8_t>;

TEST(BoardProtocol, TimesyncFrameIsTheMBotBridgesBytes) {
  const Bytes want{0xff, 0xfe, 0x08, 0x00, 0xf7, 0xc9, 0x00, 0x00,
                   0x40, 0x1e, 0x18, 0x24, 0x0a, 0x06, 0x00, 0x8c};
  EXPECT_EQ(frame(kTimesync, Timestamp{1'700'000'000'000'000}), want);
}

TEST(BoardProtocol, VelocityAndPwmCommandFrames) {
  Bytes vel{0xff, 0xfe, 0x14, 0x00, 0xeb, 0xd6, 0x00, 0, 0, 0, 0, 0, 0, 0, 0};
  for (uint8_t b : {0xcd, 0xcc, 0x4c, 0x3e, 0, 0, 0, 0, 0, 0, 0, 0x3f, 0xc7}) vel.push_back(b);
  EXPECT_EQ(frame(kVelCmd, Twist2D{0, 0.2f, 0.0f, 0.5f}), vel);
  Bytes pwm{0xff, 0xfe, 0x14, 0x00, 0xeb, 0xe6, 0x00, 0, 0, 0, 0, 0, 0, 0, 0};
  for (uint8_t b : {0, 0, 0, 0x3f, 0, 0, 0, 0xbf, 0, 0, 0, 0, 0x1b}) pwm.push_back(b);
  MotorVel p;
  p.velocity[0] = 0.5f, p.velocity[1] = -0.5f;
  EXPECT_EQ(frame(kMotorPwmCmd, p), pwm);
  Bytes reset{0xff, 0xfe, 0x14, 0x00, 0xeb, 0xd3, 0x00};
  reset.resize(reset.size() + 20, 0);
  reset.push_back(0x2c);
  EXPECT_EQ(frame(kOdometryReset, Pose2D{}), reset);
}

TEST(BoardProtocol, PayloadSizesAreTheMBotStructs) {
  EXPECT_EQ(encode(Timestamp{}).size(), 8u);
  EXPECT_EQ(encode(Pose2D{}).size(), 20u);
  EXPECT_EQ(encode(Twist2D{}).size(), 20u);
  EXPECT_EQ(encode(Encoders{}).size(), 48u);
  EXPECT_EQ(encode(Imu{}).size(), 76u);
  EXPECT_EQ(encode(MotorVel{}).size(), 20u);
  EXPECT_EQ(encode(Analog{}).size(), 32u);
  for (uint16_t t : {kTimesync, kOdometry, kVelCmd, kImu, kEncoders, kMotorPwmCmd, kVel})
    EXPECT_TRUE(known_topic(t));
  EXPECT_FALSE(known_topic(235));
  EXPECT_FALSE(known_topic(0));
}

TEST(BoardProtocol, RoundTripsEveryMessage) {
  Encoders e;
  e.utime = -5, e.ticks[0] = 1LL << 40, e.ticks[1] = -7, e.delta_ticks[1] = -3, e.delta_time = 9;
  Encoders e2;
  ASSERT_TRUE(decode(encode(e), e2));
  EXPECT_EQ(e2.ticks[0], e.ticks[0]);
  EXPECT_EQ(e2.ticks[1], -7);
  EXPECT_EQ(e2.delta_ticks[1], -3);
  EXPECT_EQ(e2.delta_time, 9);
  Imu m;
  m.gyro[2] = 1.5f, m.angles_rpy[2] = -0.25f, m.temp = 31.0f;
  Imu m2;
  ASSERT_TRUE(decode(encode(m), m2));
  EXPECT_EQ(m2.gyro[2], 1.5f);
  EXPECT_EQ(m2.angles_rpy[2], -0.25f);
  EXPECT_EQ(m2.angles_quat[0], 1.0f);
  EXPECT_EQ(m2.temp, 31.0f);
  Pose2D p{3, 1, 2, -3}, p2;
  ASSERT_TRUE(decode(encode(p), p2));
  EXPECT_EQ(p2.theta, -3.0f);
  EXPECT_FALSE(decode(encode(p), e2)) << "a pose is not an encoder message";
}

TEST(BoardProtocol, ParsesFramesSplitAnywhereAndSkipsGarbage) {
  Bytes stream{0x00, 0xff, 0x13, 0xfe};  // garbage with a false sync
  const auto a = frame(kEncoders, Encoders{7});
  const auto b = frame(kOdometry, Pose2D{8, 1, 2, 3});
  stream.insert(stream.end(), a.begin(), a.end());
  stream.insert(stream.end(), {0xff, 0xff});
  stream.insert(stream.end(), b.begin(), b.end());
  for (size_t cut = 0; cut <= stream.size(); ++cut) {
    FrameParser p;
    auto f = p.feed(std::span(stream).first(cut));
    const auto g = p.feed(std::span(stream).subspan(cut));
    f.insert(f.end(), g.begin(), g.end());
    ASSERT_EQ(f.size(), 2u) << "cut at " << cut;
    EXPECT_EQ(f[0].topic, kEncoders);
    EXPECT_EQ(f[1].topic, kOdometry);
    Pose2D got;
    ASSERT_TRUE(decode(f[1].payload, got));
    EXPECT_EQ(got.utime, 8);
    EXPECT_EQ(p.pending(), 0u);
  }
}

TEST(BoardProtocol, RefusesCorruptionUnknownTopicsAndFalseLengths) {
  FrameParser p;
  auto good = frame(kVel, Twist2D{1, 0.1f, 0, 0.2f});
  auto bad = good;
  bad[10] ^= 0x40;  // a flipped payload bit
  EXPECT_TRUE(p.feed(bad).empty());
  EXPECT_EQ(p.stats().bad_checksums, 1);
  const auto unknown = frame(235, Bytes(4, 1));
  EXPECT_TRUE(p.feed(unknown).empty());
  EXPECT_EQ(p.stats().unknown_topics, 1);
  const auto wrong = frame(kVel, Bytes(8, 0));
  EXPECT_TRUE(p.feed(wrong).empty());
  EXPECT_EQ(p.stats().wrong_sizes, 1);
  // A header claiming 60000 bytes (checksum right): refused at once, not waited for.
  Bytes huge{0xff, 0xfe, 0x60, 0xea, 0, 0xd6, 0x00};
  huge[4] = checksum(std::span(huge).subspan(2, 2));
  EXPECT_TRUE(p.feed(huge).empty());
  EXPECT_EQ(p.feed(good).size(), 1u) << "the next good frame is found";
  EXPECT_LT(p.pending(), 8u);
  EXPECT_THROW(frame(kVel, Bytes(300, 0)), std::invalid_argument);
}

TEST(BoardProtocol, RandomGarbageNeverCrashesAndGoodFramesSurvive) {
  std::mt19937 rng(5);
  FrameParser p;
  size_t good = 0, sent = 0;
  for (int round = 0; round < 2000; ++round) {
    Bytes junk(rng() % 40);
    for (auto& b : junk) b = static_cast<uint8_t>(rng() % 3 == 0 ? 0xff : rng());
    good += p.feed(junk).size();
    const auto f = frame(kImu, Imu{round});
    good += p.feed(f).size();
    ++sent;
  }
  EXPECT_GE(good, sent * 9 / 10) << "a frame lost only to garbage that looked like a header";
  EXPECT_LT(p.pending(), 300u);
}

}  // namespace
}  // namespace mbot::board
