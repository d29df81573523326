#include "evals/drift.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace mbot::evals {
namespace {

// A straight 2 m drive, the odometry 5% long: position errors grow with the distance; over each
// 1 m stretch the odometry is 5 cm long; the path is the same line (no deviation from it).
TEST(Drift, AScaleErrorOnAStraightLine) {
  std::vector<Pose2> truth, odo;
  for (int i = 0; i <= 200; ++i) {
    truth.push_back({0.01 * i, 0, 0});
    odo.push_back({0.0105 * i, 0, 0});
  }
  const auto d = drift_stats(truth, odo);
  EXPECT_NEAR(d.path_m, 2.0, 1e-9);
  EXPECT_NEAR(d.final_pos_err_m, 0.1, 1e-9);
  EXPECT_NEAR(d.mean_pos_err_m, 0.05, 1e-9);
  EXPECT_NEAR(d.per_m_pct, 5.0, 1e-6);
  EXPECT_NEAR(d.heading_deg_per_m, 0.0, 1e-9);
  // the last 10 cm run past the end of the true path
  EXPECT_NEAR(d.max_path_dev_m, 0.1, 1e-9);
  EXPECT_EQ(d.windows, 101);
  EXPECT_THROW(drift_stats(truth, {}), std::invalid_argument);
}

// The same line with the odometry turned 1 deg: it leaves the path by sin(1 deg) per metre.
TEST(Drift, AHeadingErrorLeavesThePath) {
  std::vector<Pose2> truth, odo;
  const double a = kPi / 180;
  for (int i = 0; i <= 100; ++i) {
    truth.push_back({0.01 * i, 0, 0});
    odo.push_back({0.01 * i * std::cos(a), 0.01 * i * std::sin(a), a});
  }
  const auto d = drift_stats(truth, odo);
  EXPECT_NEAR(d.final_heading_err_deg, 1.0, 1e-9);
  EXPECT_NEAR(d.max_path_dev_m, std::sin(a), 1e-6);
}

TEST(Drift, TotalsOfDistanceAndHeading) {
  // a quarter circle of radius 1 m in 10 s; the odometry 2% long and turning 30% too far
  std::vector<double> t;
  std::vector<Pose2> truth, odo;
  for (int i = 0; i <= 1000; ++i) {
    const double s = kPi / 2 * i / 1000.0;
    t.push_back(0.01 * i);
    truth.push_back({std::sin(s), 1 - std::cos(s), s});
    odo.push_back({1.02 * std::sin(s), 1.02 * (1 - std::cos(s)), 1.3 * s});
  }
  const auto k = odometry_scales(t, truth, odo);
  EXPECT_NEAR(k.distance, 1.02, 1e-9);
  EXPECT_NEAR(k.heading, 1.3, 1e-9);
}

TEST(Drift, GyroScaleWithItsBiasRemoved) {
  // 10 s still, then one smooth turn of 360 deg in 4 s; the gyro reads 1% high plus a 0.01
  // rad/s bias
  std::vector<HeadingSample> rates, truth;
  for (int i = 0; i <= 1500; ++i) {
    const int64_t us = i * 10'000;
    const double t = std::clamp(0.01 * i - 10.0, 0.0, 4.0);
    const double th = kPi * (1 - std::cos(kPi * t / 4)), w = kPi * kPi / 4 * std::sin(kPi * t / 4);
    rates.push_back({us, 1.01 * w + 0.01});
    truth.push_back({us, wrap_angle(th)});
  }
  EXPECT_NEAR(gyro_scale_error(rates, truth), 1.01, 2e-3);
  // too little rotation to say
  std::vector<HeadingSample> small(truth.begin(), truth.begin() + 1050);
  EXPECT_EQ(gyro_scale_error(rates, small), 0.0);
}

}  // namespace
}  // namespace mbot::evals
