// The host link against the board emulator, byte for byte through the protocol: the timesync
// starts the board, commands reach the wheels with the right wheel mirrored on the wire and not in
// the readings, the watchdog stops the motors when the host goes quiet, garbage is survived.
#include "board/board_link.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "board/board_emulator.hpp"

namespace mbot::board {
namespace {

// A robot on the bench: wheels turn as the firmware's default calibration says (duty = 0.07 s/rad
// * omega + 0.06), at once; time is set by the test.
struct BenchHal : fw::Hal {
  int64_t now = 0;
  double ticks[2] = {0, 0};
  float duty[2] = {0, 0};
  int64_t encoder_ticks(int w) override { return static_cast<int64_t>(ticks[w]); }
  fw::ImuSample read_imu() override { return {0.0f, 0.0f, 0.0f, true}; }
  void set_pwm(float l, float r) override { duty[0] = l, duty[1] = r; }
  int64_t micros() override { return now; }
  void advance(int64_t us) {
    now += us;
    for (int w = 0; w < 2; ++w) {
      const double omega = std::max(0.0, std::abs(duty[w]) - 0.06) / 0.07;
      ticks[w] += (duty[w] < 0 ? -1 : 1) * omega * 1632.0 / (2 * 3.14159265) * us * 1e-6;
    }
  }
};

struct Bench {
  BenchHal hal;
  BoardEmulator board;
  BoardLink link;
  int64_t host_offset = 1'700'000'000'000'000;  // the host's clock: epoch microseconds
  Readings last;
  int64_t host_now() const { return hal.now + host_offset; }
  void to_board(const std::vector<uint8_t>& b) { board.receive(b, hal); }
  /// One 10 ms control tick: the host sends what is due, the board steps and answers.
  void tick(bool host_alive = true) {
    if (host_alive) to_board(link.poll(host_now()));
    hal.advance(10'000);
    last = link.receive(board.tick(hal), host_now());
  }
};

TEST(BoardLink, SilentUntilTheFirstTimesyncThenStampedInTheHostsClock) {
  Bench b;
  b.hal.now = 5'000'000;  // the board has been up for 5 s
  EXPECT_TRUE(b.board.tick(b.hal).empty());
  EXPECT_FALSE(b.board.comms_ok());
  b.tick();
  ASSERT_EQ(b.last.encoders.size(), 1u);
  EXPECT_EQ(b.last.odometry.size(), 1u);
  EXPECT_EQ(b.last.imu.size(), 1u);
  EXPECT_EQ(b.last.frames(), 7u) << "encoders, odometry, imu, vel, motor vel, analog, motor pwm";
  EXPECT_NEAR(static_cast<double>(b.last.encoders[0].utime), static_cast<double>(b.host_now()),
              20'000.0);
  EXPECT_TRUE(b.link.up(b.host_now()));
  EXPECT_EQ(b.link.news(b.host_now()), std::vector<std::string>{"board link up"});
}

TEST(BoardLink, VelocityCommandDrivesBothWheelsForwardAndTheRightIsMirroredOnTheWire) {
  Bench b;
  for (int i = 0; i < 100; ++i) {
    b.to_board(b.link.velocity(0.2f, 0.0f, b.host_now()));
    b.tick();
  }
  EXPECT_GT(b.hal.duty[0], 0.05f);
  EXPECT_GT(b.hal.duty[1], 0.05f) << "the robot's right duty is forward positive";
  ASSERT_FALSE(b.last.encoders.empty());
  EXPECT_GT(b.last.encoders[0].ticks[0], 100);
  EXPECT_GT(b.last.encoders[0].ticks[1], 100) << "the link undoes the mirror";
  EXPECT_GT(b.last.odometry[0].x, 0.05f);
  EXPECT_NEAR(b.last.velocity[0].vx, 0.2f, 0.05f);
  // On the wire the right wheel's ticks count down.
  FrameParser p;
  b.hal.advance(10'000);
  for (const auto& f : p.feed(b.board.tick(b.hal)))
    if (f.topic == kEncoders) {
      Encoders e;
      ASSERT_TRUE(decode(f.payload, e));
      EXPECT_LT(e.ticks[1], -100);
      EXPECT_GT(e.ticks[0], 100);
    }
}

TEST(BoardLink, RawDutyReachesTheWheelsAtOnce) {
  Bench b;
  b.tick();
  b.to_board(b.link.pwm(0.3f, -0.2f, b.host_now()));
  EXPECT_FLOAT_EQ(b.hal.duty[0], 0.3f) << "applied on receipt, before the next tick";
  EXPECT_FLOAT_EQ(b.hal.duty[1], -0.2f);
  EXPECT_EQ(b.board.mode(), DriveMode::kPwm);
  b.tick();
  ASSERT_EQ(b.last.duty.size(), 1u);
  EXPECT_FLOAT_EQ(b.last.duty[0].velocity[1], -0.2f);
}

TEST(BoardLink, TheWatchdogStopsTheMotorsWhenTheHostGoesQuiet) {
  Bench b;
  b.tick();
  b.to_board(b.link.pwm(0.5f, 0.5f, b.host_now()));
  int ticks_running = 0;
  for (int i = 0; i < 100 && b.hal.duty[0] != 0.0f; ++i, ++ticks_running) b.tick(false);
  EXPECT_EQ(b.hal.duty[0], 0.0f);
  EXPECT_LE(ticks_running, 26) << "stopped within the 0.25 s comms timeout";
  EXPECT_TRUE(b.last.encoders.empty()) << "and silent, as the stock firmware is";
  b.tick(false);
  EXPECT_FALSE(b.board.comms_ok());
  for (int i = 0; i < 30; ++i) b.hal.advance(10'000);
  EXPECT_FALSE(b.link.up(b.host_now()));
  b.link.news(b.host_now());  // "up" first
  // The host comes back: a timesync restarts the board, the old duty is not resumed by itself
  // until the host sends one.
  b.link.restart();
  b.tick();
  EXPECT_TRUE(b.board.comms_ok());
  EXPECT_FALSE(b.last.encoders.empty());
}

TEST(BoardLink, VelocityModeStopsOnTheCoresCommandWatchdogEvenWithTimesyncs) {
  Bench b;
  for (int i = 0; i < 50; ++i) {
    b.to_board(b.link.velocity(0.3f, 0.0f, b.host_now()));
    b.tick();
  }
  ASSERT_GT(b.hal.duty[0], 0.05f);
  for (int i = 0; i < 60; ++i) b.tick();  // timesyncs only: the controller has died
  EXPECT_EQ(b.hal.duty[0], 0.0f);
  EXPECT_EQ(b.hal.duty[1], 0.0f);
}

TEST(BoardLink, GarbageEitherWayIsSurvived) {
  Bench b;
  std::mt19937 rng(3);
  for (int i = 0; i < 500; ++i) {
    std::vector<uint8_t> junk(rng() % 64);
    for (auto& x : junk) x = static_cast<uint8_t>(rng() % 4 == 0 ? 0xff : rng());
    b.to_board(junk);
    b.link.receive(junk, b.host_now());
    b.tick();
  }
  EXPECT_TRUE(b.board.comms_ok());
  EXPECT_FALSE(b.last.encoders.empty());
  EXPECT_LT(std::abs(b.hal.duty[0]), 1.01f);
}

TEST(LoopTiming, JitterIsTheDistanceFromTheMedianPeriod) {
  LoopTiming t;
  int64_t now = 0;
  for (int i = 0; i < 100; ++i) t.ran_at(now += (i == 50 ? 13'000 : 10'000));
  const auto s = t.summary();
  EXPECT_EQ(s.periods, 99);
  EXPECT_EQ(s.jitter_p50_us, 0.0);
  EXPECT_EQ(s.jitter_max_us, 3'000.0);
  EXPECT_NEAR(s.mean_us, 10'030.0, 1.0);
  EXPECT_EQ(s.median_us, 10'000.0);
}

}  // namespace
}  // namespace mbot::board
