#include "common/clock_offset.hpp"

#include <gtest/gtest.h>

#include <random>

namespace mbot {
namespace {

constexpr int64_t kTick = 10'000;  // a 100 Hz stream

TEST(ClockOffset, ASenderOnTheReceiversClockIsLeftAsItIs) {
  ClockOffset c;
  for (int64_t t = 0; t < 3'000'000; t += kTick) {
    c.on_arrival(t, t);
    EXPECT_EQ(c.to_receiver(t), t);
  }
  EXPECT_EQ(c.estimate_us(), 0);
  EXPECT_EQ(c.changes(), 0);
}

TEST(ClockOffset, ASenderAheadFromTheStartIsCorrectedWithoutGoingBack) {
  ClockOffset c;
  int64_t last = -1;
  for (int64_t t = 0; t < 3'000'000; t += kTick) {
    const int64_t stamp = t + 200'000;  // the board 0.2 s ahead
    c.on_arrival(stamp, t);
    const int64_t out = c.to_receiver(stamp);
    EXPECT_GT(out, last);
    last = out;
    if (t >= 500'000) {
      EXPECT_EQ(out, t);  // slewed in within 0.4 s of the estimate
    }
  }
  EXPECT_EQ(c.estimate_us(), 200'000);
  EXPECT_EQ(c.changes(), 1);
}

TEST(ClockOffset, AnOffsetThatAppearsMidStreamIsFollowedWithinTheWindowAndTheSlew) {
  ClockOffset c;  // the faults eval: the offset from 1 s of simulated time
  int64_t last = -1;
  for (int64_t t = 0; t < 4'000'000; t += kTick) {
    const int64_t stamp = t >= 1'000'000 ? t + 200'000 : t;
    c.on_arrival(stamp, t);
    const int64_t out = c.to_receiver(stamp);
    EXPECT_GT(out, last) << t;
    last = out;
    if (t < 1'000'000 || t >= 2'000'000) {
      EXPECT_EQ(out, t) << t;  // half a window + 0.4 s slew
    }
  }
}

TEST(ClockOffset, LatencyIsNotTakenForASenderBehind) {
  ClockOffset c;  // 100 +- 50 ms on the link: stamps older than the receiver's clock
  std::mt19937_64 rng(1);
  std::uniform_int_distribution<int64_t> delay(50'000, 150'000);
  for (int64_t t = 0; t < 3'000'000; t += kTick) {
    c.on_arrival(t, t + delay(rng));
    EXPECT_EQ(c.to_receiver(t), t);
  }
  EXPECT_EQ(c.estimate_us(), 0);
}

TEST(ClockOffset, JitterWithinTheDeadbandMovesNothing) {
  ClockOffset c;  // a receiver's clock known to 15 ms (a timesync between messages)
  std::mt19937_64 rng(2);
  std::uniform_int_distribution<int64_t> early(0, 15'000);
  for (int64_t t = 0; t < 3'000'000; t += kTick) c.on_arrival(t, t - early(rng));
  EXPECT_EQ(c.estimate_us(), 0);
}

TEST(ClockOffset, StrayStampsDoNotMoveTheMedian) {
  ClockOffset c;  // one message in ten claims to be 5 s ahead
  for (int64_t t = 0, i = 0; t < 3'000'000; t += kTick, ++i) {
    const int64_t stamp = i % 10 == 0 ? t + 5'000'000 : t;
    c.on_arrival(stamp, t);
  }
  EXPECT_EQ(c.estimate_us(), 0);
}

TEST(ClockOffset, ASenderWhoseClockWentBackStartsAfresh) {
  ClockOffset c;
  for (int64_t t = 0; t < 2'000'000; t += kTick) c.on_arrival(t + 300'000, t);
  EXPECT_EQ(c.estimate_us(), 300'000);
  for (int64_t t = 0; t < 2'000'000; t += kTick) c.on_arrival(t, 2'000'000 + t);  // restarted
  EXPECT_EQ(c.estimate_us(), 0);  // its stamps are now behind: latency or not, not corrected
}

TEST(ClockOffset, TooFewSamplesDecideNothing) {
  ClockOffset c;
  for (int i = 0; i < 4; ++i) c.on_arrival(i * kTick + 200'000, i * kTick);
  EXPECT_EQ(c.estimate_us(), 0);
  c.on_arrival(4 * kTick + 200'000, 4 * kTick);
  EXPECT_EQ(c.estimate_us(), 200'000);
}

}  // namespace
}  // namespace mbot
