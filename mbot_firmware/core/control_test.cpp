// PID, conditional integrator and low-pass filter against closed forms.
#include "mbot_firmware/core/control.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mbot::fw {
namespace {

TEST(LowPass, MatchesTheExponentialStepResponse) {
  LowPass lp(0.1f);
  float y = 0;
  for (int i = 0; i < 10; ++i) y = lp.update(1.0f, 0.01f);  // t = 0.1 s = tau
  EXPECT_NEAR(y, 1.0f - std::exp(-1.0f), 1e-5);
}

TEST(Pid, ProportionalOnlyIsKpTimesError) {
  Pid pid({2.0f, 0.0f, 0.0f, 10.0f});
  EXPECT_FLOAT_EQ(pid.update(1.0f, 0.25f, 0.01f), 1.5f);
}

TEST(Pid, IntegratesOnlyInsideTheFivePercentBand) {
  PidGains g{0.0f, 1.0f, 0.0f, 10.0f, 0.05f, 0.0f};
  Pid pid(g);
  pid.update(1.0f, 0.5f, 0.1f);  // error 50% of setpoint: no integration
  EXPECT_FLOAT_EQ(pid.integral(), 0.0f);
  pid.update(1.0f, 0.97f, 0.1f);  // error 3%: integrates e * dt
  EXPECT_NEAR(pid.integral(), 0.003f, 1e-6);
}

TEST(Pid, OutputAndIntegralAreClamped) {
  PidGains g{100.0f, 10.0f, 0.0f, 0.5f, 1.0f, 100.0f};
  Pid pid(g);
  for (int i = 0; i < 1000; ++i) EXPECT_LE(std::abs(pid.update(1.0f, 0.0f, 0.1f)), 0.5f);
  EXPECT_LE(pid.integral() * 10.0f, 0.5f + 1e-6);
}

TEST(Pid, DerivativeActsOnMeasurementNotSetpoint) {
  Pid pid({0.0f, 0.0f, 1.0f, 10.0f});
  pid.update(0.0f, 0.0f, 0.1f);
  EXPECT_FLOAT_EQ(pid.update(5.0f, 0.0f, 0.1f), 0.0f);  // setpoint step: no kick
  EXPECT_NEAR(pid.update(5.0f, 0.1f, 0.1f), -1.0f, 1e-5);
}

TEST(MotorCalibration, AffineFeedForwardPerDirection) {
  MotorCalibration c;
  c.slope_pos[0] = 0.07f, c.intercept_pos[0] = 0.06f, c.slope_neg[0] = 0.08f,
  c.intercept_neg[0] = -0.05f;
  EXPECT_FLOAT_EQ(c.duty_for(0, 10.0f), 0.76f);
  EXPECT_FLOAT_EQ(c.duty_for(0, -10.0f), -0.85f);
  EXPECT_FLOAT_EQ(c.duty_for(0, 0.0f), 0.0f);
}

}  // namespace
}  // namespace mbot::fw
