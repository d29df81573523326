// Odometry kinematics, gyro fusion and the watchdog, on synthetic tick and gyro streams.
#include "mbot_firmware/core/firmware.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mbot::fw {
namespace {
constexpr float kPiF = 3.14159265f;

TEST(Odometry, StraightLineFromTicks) {
  RobotGeometry g;  // 1632 ticks per rev, r = 0.042
  Odometry o(g);
  for (int i = 0; i < 100; ++i) o.update(16, 16, 0.0f, false, 0.01f);
  EXPECT_NEAR(o.encoder_pose().x, 1600.0f / 1632.0f * 2 * kPiF * 0.042f, 1e-4);
  EXPECT_NEAR(o.encoder_pose().y, 0.0f, 1e-6);
}

TEST(Odometry, InPlaceTurnGivesArcOverTrack) {
  RobotGeometry g;
  Odometry o(g);
  const int ticks = 100;
  o.update(-ticks, ticks, 0.0f, false, 0.01f);
  const float arc = 2 * kPiF * 0.042f * ticks / 1632.0f;
  EXPECT_NEAR(o.encoder_pose().theta, 2 * arc / 0.16f, 1e-5);
  EXPECT_NEAR(o.encoder_pose().x, 0.0f, 1e-6);
}

TEST(Odometry, FusedHeadingFollowsTheGyroNotTheEncoders) {
  Odometry o;
  // Wheels claim a turn, the gyro says 0.5 rad/s for 1 s.
  for (int i = 0; i < 100; ++i) o.update(-3, 3, 0.5f, true, 0.01f);
  EXPECT_NEAR(o.fused_pose().theta, 0.5f, 1e-3);
  EXPECT_GT(std::abs(o.encoder_pose().theta - 0.5f), 0.1f);
}

TEST(Odometry, ACalibratedGyroScaleIsDividedOut) {
  // The gyro reads 2% high: uncalibrated, the heading is 2% long; with gyro_scale 1.02, exact.
  OdometryOptions cal;
  cal.gyro_scale = 1.02f;
  Odometry raw, fixed({}, cal);
  for (int i = 0; i < 100; ++i) {
    raw.update(-3, 3, 1.02f * 0.5f, true, 0.01f);
    fixed.update(-3, 3, 1.02f * 0.5f, true, 0.01f);
  }
  EXPECT_NEAR(raw.fused_pose().theta, 0.51f, 1e-3);
  EXPECT_NEAR(fixed.fused_pose().theta, 0.5f, 1e-3);
  EXPECT_NEAR(fixed.gyro_rate(1.02f * 0.5f), 0.5f, 1e-6);
}

TEST(Odometry, SlowTurnWithoutTicksIsNotMistakenForStandingStill) {
  Odometry o;
  for (int i = 0; i < 100; ++i) o.update(0, 0, 0.25f, true, 0.01f);  // turning, no tick yet
  EXPECT_NEAR(o.fused_pose().theta, 0.25f, 1e-3);
  EXPECT_NEAR(o.gyro_bias(), 0.0f, 1e-6);
}

TEST(Odometry, EstimatesGyroBiasWhileStillAndHoldsHeading) {
  Odometry o;
  for (int i = 0; i < 300; ++i) o.update(0, 0, 0.01f, true, 0.01f);
  EXPECT_NEAR(o.gyro_bias(), 0.01f, 1e-4);
  // Only the first still_time_s (0.25 s) integrates the biased gyro: 0.25 s * 0.01 rad/s.
  EXPECT_NEAR(o.fused_pose().theta, 0.0025f, 1.5e-4);
  for (int i = 0; i < 100; ++i)
    o.update(16, 16, 0.01f, true, 0.01f);              // driving straight, biased gyro
  EXPECT_NEAR(o.fused_pose().theta, 0.0025f, 2.5e-4);  // no further drift while driving
}

TEST(Firmware, WatchdogStopsMotorsAfterTimeout) {
  FirmwareConfig cfg;
  cfg.watchdog_timeout_s = 0.5f;
  Firmware f(cfg);
  FirmwareInputs in;
  in.now_us = 0;
  EXPECT_TRUE(f.watchdog_tripped() || f.step(in).pwm[0] == 0.0f);  // no command yet
  f.set_command(0.2f, 0.0f, 0);
  for (int i = 1; i <= 40; ++i) {
    in.now_us = i * 10'000;
    const auto out = f.step(in);
    EXPECT_GT(out.pwm[0], 0.0f) << i;
    EXPECT_FALSE(f.watchdog_tripped());
  }
  for (int i = 41; i <= 60; ++i) {
    in.now_us = i * 10'000;
    const auto out = f.step(in);
    if (i > 50) {
      EXPECT_TRUE(f.watchdog_tripped());
      EXPECT_EQ(out.pwm[0], 0.0f);
      EXPECT_EQ(out.pwm[1], 0.0f);
    }
  }
  EXPECT_EQ(f.watchdog_trips(), 1);
}

TEST(Firmware, FeedForwardAloneGivesCalibratedDutyForWheelSetpoint) {
  FirmwareConfig cfg;
  cfg.body_loop = false;
  cfg.wheel_pid.kp = cfg.wheel_pid.ki = 0.0f;
  Firmware f(cfg);
  f.set_command(0.42f, 0.0f, 0);
  FirmwareInputs in;
  const auto out = f.step(in);
  const float omega = 0.42f / 0.042f;
  EXPECT_NEAR(out.wheel_sp[0], omega, 1e-4);
  EXPECT_NEAR(out.pwm[0], 0.07f * omega + 0.06f, 1e-4);
}

TEST(Firmware, WheelSetpointsKeepTheirRatioWhenLimited) {
  FirmwareConfig cfg;
  cfg.body_loop = false;
  cfg.max_wheel_speed = 5.0f;
  Firmware f(cfg);
  f.set_command(1.0f, 2.0f, 0);
  const auto out = f.step(FirmwareInputs{});
  EXPECT_NEAR(std::max(std::abs(out.wheel_sp[0]), std::abs(out.wheel_sp[1])), 5.0f, 1e-4);
  const float ratio = (1.0f - 0.08f * 2.0f) / (1.0f + 0.08f * 2.0f);
  EXPECT_NEAR(out.wheel_sp[0] / out.wheel_sp[1], ratio, 1e-4);
}

}  // namespace
}  // namespace mbot::fw
