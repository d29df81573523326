// Clock alignment, gyro units and timed pose series on synthetic signals with known answers.
#include "common/clock_align.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "common/trajectory.hpp"

namespace mbot {
namespace {

/// A robot turning back and forth: heading(t) = 0.8 sin(0.7 t) (t in s).
double heading(double t) { return 0.8 * std::sin(0.7 * t); }

TEST(ClockAlign, RecoversAKnownOffsetFromMedianLagsAndYawRates) {
  ClockSamples s;
  const int64_t offset = 230'000;  // reference time = robot time + 0.23 s
  for (int64_t t = 0; t < 20'000'000; t += 10'000) {
    s.robot_heading.push_back({t, heading(t * 1e-6)});
    s.robot_lag.push_back(300'000.0);  // logged 0.3 s after the robot stamped it
  }
  for (int64_t t = offset; t < 20'000'000; t += 10'000) {
    s.reference_heading.push_back({t, heading((t - offset) * 1e-6)});
    s.reference_lag.push_back(100'000.0);  // the coarse estimate (0.2 s) is 30 ms off
  }
  EXPECT_NEAR(static_cast<double>(align_clocks(s)), offset, 5'000);
}

TEST(ClockAlign, WithoutRobotMessagesTheCoarseOffsetIsZero) {
  ClockSamples s;
  EXPECT_EQ(align_clocks(s), 0);
}

TEST(GyroUnits, DegreesPerSecondAreRecognizedAndIntegrated) {
  std::vector<HeadingSample> truth, deg, rad;
  for (int64_t t = 0; t <= 10'000'000; t += 20'000) {
    const double s = t * 1e-6;
    truth.push_back({t, wrap_angle(0.5 * s)});  // 0.5 rad/s
    deg.push_back({t, 0.5 * 180 / kPi});
    rad.push_back({t, 0.5});
  }
  EXPECT_NEAR(gyro_scale_to_rad(deg, truth), kPi / 180, 1e-12);
  EXPECT_EQ(gyro_scale_to_rad(rad, truth), 1.0);
  const auto h = integrate_gyro(deg, kPi / 180);
  EXPECT_NEAR(h.back().theta, wrap_angle(5.0), 1e-9);
  EXPECT_EQ(h.front().theta, 0.0);
}

TEST(Trajectory, PoseAtInterpolatesAndRefusesGapsAndOutside) {
  std::vector<TimedPose> v = {{1'000'000, {1, 0, 0}}, {0, {0, 0, 0}}, {3'000'000, {3, 0, 0}}};
  sort_by_time(v);
  Pose2 p;
  ASSERT_TRUE(pose_at(v, 500'000, p, 1'500'000));
  EXPECT_NEAR(p.x, 0.5, 1e-12);
  EXPECT_FALSE(pose_at(v, 2'000'000, p, 1'500'000));  // between samples 2 s apart
  EXPECT_TRUE(pose_at(v, 2'000'000, p, 2'000'000));
  EXPECT_NEAR(p.x, 2.0, 1e-12);
  EXPECT_FALSE(pose_at(v, -1, p, 1'000'000));
  EXPECT_FALSE(pose_at(v, 3'000'001, p, 1'000'000));
}

}  // namespace
}  // namespace mbot
