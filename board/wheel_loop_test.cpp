// The host's wheel loop on its own timer: it steps on the newest reading in the board's time,
// holds its duty through a late reading and stops the wheels when the readings stop.
#include "board/wheel_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mbot::board {
namespace {

constexpr int64_t kHost0 = 1'700'000'000'000'000;  // the host's clock (epoch us)

WheelTicks ticks(int64_t left, int64_t right) {
  WheelTicks t;
  t.ticks[0] = left, t.ticks[1] = right;
  return t;
}

TEST(HostWheelLoop, NoDutyBeforeTheFirstReading) {
  HostWheelLoop loop{fw::FirmwareConfig{}};
  EXPECT_FALSE(loop.step(kHost0).has_value());
  EXPECT_EQ(loop.summary().steps.periods, 0);
}

TEST(HostWheelLoop, StepsOnTheNewestReadingInTheBoardsTime) {
  const fw::FirmwareConfig cfg;
  HostWheelLoop loop{cfg};
  loop.reading(ticks(0, 0), 0, kHost0);
  ASSERT_TRUE(loop.step(kHost0 + 5000)->out.has_value());
  // Two readings arrive between steps (the first one late): the step takes the newest, and the
  // core's dt is the board's 20 ms between the readings it used, not the host's 10 ms.
  const int64_t d = 100;
  loop.reading(ticks(d / 2, d / 2), 10'000, kHost0 + 17'000);
  loop.reading(ticks(d, d), 20'000, kHost0 + 20'500);
  const auto s = loop.step(kHost0 + 25'000);
  ASSERT_TRUE(s && s->out);
  EXPECT_EQ(s->board_us, 20'000);
  EXPECT_EQ(s->out->dticks[0], d);
  // The speed filter has seen one sample of the true speed: it reads between 0 and it, with the
  // 20 ms dt (a 10 ms one would read twice as fast).
  const double omega = d * 2 * M_PI / cfg.geometry.ticks_per_rev / 0.02;
  const double alpha = 1 - std::exp(-0.02 / cfg.speed_filter_tau_s);
  EXPECT_NEAR(s->out->wheel_meas[0], alpha * omega, 0.02 * omega);
  const auto sum = loop.summary();
  EXPECT_EQ(sum.fresh, 2);
  EXPECT_EQ(sum.arrivals.periods, 2);
  EXPECT_DOUBLE_EQ(sum.age_max_us, 5000);  // each used reading was 4.5-5 ms old at its step
  EXPECT_DOUBLE_EQ(sum.age_p50_us, 4500);
}

TEST(HostWheelLoop, HoldsItsDutyThroughALateReadingThenStopsTheWheels) {
  fw::FirmwareConfig cfg;
  HostWheelLoop loop{cfg, 3};
  int64_t board = 0, host = kHost0, tick = 0;
  loop.reading(ticks(0, 0), board, host);
  loop.step(host + 5000);
  loop.command(0.3f, 0.0f);
  float duty = 0;
  for (int i = 0; i < 20; ++i) {  // driving: the wheels turn 20 ticks per period
    board += 10'000, host += 10'000, tick += 20;
    loop.reading(ticks(tick, tick), board, host);
    const auto s = loop.step(host + 5000);
    ASSERT_TRUE(s && s->out);
    duty = s->duty[0];
  }
  ASSERT_GT(duty, 0.1f);
  // The readings stop: three periods of the last duty, then the wheels stop.
  for (int i = 1; i <= 5; ++i) {
    const auto s = loop.step(host + 5000 + i * 10'000);
    ASSERT_TRUE(s);
    EXPECT_FALSE(s->out.has_value());
    EXPECT_FLOAT_EQ(s->duty[0], i * 10'000 + 5000 <= 30'000 ? duty : 0.0f) << "step " << i;
  }
  const auto sum = loop.summary();
  EXPECT_EQ(sum.held, 2);
  EXPECT_EQ(sum.stopped, 3);
  EXPECT_EQ(sum.steps.periods, 1 + 20 + 5 - 1);
  EXPECT_DOUBLE_EQ(sum.steps.jitter_max_us, 0);  // the steps came on the timer's period
}

TEST(HostWheelLoop, AsksToRephaseWhenTheReadingsDriftAgainstTheSteps) {
  HostWheelLoop loop{fw::FirmwareConfig{}};
  auto run = [&](int64_t& host, int64_t age) {  // a window of readings, each `age` before its step
    for (int i = 0; i < HostWheelLoop::kAgeWindow; ++i) {
      host += 10'000;
      loop.reading(ticks(0, 0), host, host);
      loop.step(host + age);
    }
  };
  int64_t host = kHost0;
  run(host, 5000);  // half a period: where the timer was put
  EXPECT_FALSE(loop.wants_rephase());
  run(host, 2000);  // the board's clock has drifted: its readings now come just before a step
  EXPECT_TRUE(loop.wants_rephase());
  EXPECT_FALSE(loop.wants_rephase());  // asked once per window
  EXPECT_EQ(loop.summary().rephases, 1);
}

}  // namespace
}  // namespace mbot::board
