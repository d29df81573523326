#include "common/stop_latency.hpp"

#include <gtest/gtest.h>

namespace mbot {
namespace {

// 100 Hz truth; the robot drives at v until `stop_at`, then slows to a stand over `brake_s`.
struct Drive {
  StopLatency sl;
  double x = 0;
  void step(int i, double v) {
    x += v * 0.01;
    sl.on_truth(static_cast<int64_t>(i) * 10'000, {x, 0, 0});
  }
};

TEST(StopLatency, MeasuresFromTheLastCommandToStandingStill) {
  Drive d;
  for (int i = 0; i <= 100; ++i) {  // 1 s of commands at 20 Hz while driving
    d.step(i, 0.3);
    if (i % 5 == 0) d.sl.on_command("MBOT_MOTOR_COMMAND");
  }
  // silence: 0.3 s more at speed (the watchdog), then 0.1 s of braking, then standing for 2 s
  for (int i = 101; i <= 130; ++i) d.step(i, 0.3);
  for (int i = 131; i <= 140; ++i) d.step(i, 0.3 * (140 - i) / 10.0);
  for (int i = 141; i <= 340; ++i) d.step(i, 0.0);
  d.sl.on_command("MBOT_MOTOR_COMMAND");  // back (a restarted controller)
  const auto gaps = d.sl.gaps();
  ASSERT_EQ(gaps.size(), 1u);
  EXPECT_EQ(gaps[0].channel, "MBOT_MOTOR_COMMAND");
  EXPECT_NEAR(gaps[0].last_command_s, 1.0, 1e-9);
  EXPECT_NEAR(gaps[0].gap_s, 2.4, 1e-6);
  ASSERT_TRUE(gaps[0].stop_latency_s);
  EXPECT_NEAR(*gaps[0].stop_latency_s, 0.40, 0.015);
  EXPECT_NEAR(*d.sl.worst_s(), 0.40, 0.015);
}

TEST(StopLatency, ShortSilencesAreNotGapsAndAStandingRobotStopsAtOnce) {
  Drive d;
  for (int i = 0; i <= 100; ++i) {
    d.step(i, 0.0);
    if (i % 50 == 0) d.sl.on_command("MBOT_WHEEL_PWM");  // 0.5 s silences: not gaps
  }
  EXPECT_TRUE(d.sl.gaps().empty());
  EXPECT_FALSE(d.sl.worst_s());
  for (int i = 101; i <= 300; ++i) d.step(i, 0.0);  // 2 s silence, standing: an open gap
  const auto gaps = d.sl.gaps();
  ASSERT_EQ(gaps.size(), 1u);
  EXPECT_NEAR(*gaps[0].stop_latency_s, 0.0, 1e-9);
}

TEST(StopLatency, ARobotThatNeverStopsReportsTheWholeGap) {
  Drive d;
  d.step(0, 0.2);
  d.sl.on_command("MBOT_MOTOR_COMMAND");
  for (int i = 1; i <= 200; ++i) d.step(i, 0.2);
  const auto gaps = d.sl.gaps();
  ASSERT_EQ(gaps.size(), 1u);
  EXPECT_FALSE(gaps[0].stop_latency_s);
  EXPECT_NEAR(*d.sl.worst_s(), 2.0, 1e-6);
}

TEST(StopLatency, GapsAreSaidAsJsonWithNullForARobotThatDidNotStop) {
  const auto j = command_gaps_json({{"MBOT_WHEEL_PWM", 12.5, 3.5, 0.42},
                                    {"MBOT_MOTOR_COMMAND", 20.0, 1.0, std::nullopt}});
  ASSERT_TRUE(j.is_array());
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0]["channel"], "MBOT_WHEEL_PWM");
  EXPECT_DOUBLE_EQ(j[0]["last_command_s"].get<double>(), 12.5);
  EXPECT_DOUBLE_EQ(j[0]["gap_s"].get<double>(), 3.5);
  EXPECT_DOUBLE_EQ(j[0]["stop_latency_s"].get<double>(), 0.42);
  EXPECT_TRUE(j[1]["stop_latency_s"].is_null());
  EXPECT_TRUE(command_gaps_json({}).is_array());
}

}  // namespace
}  // namespace mbot
