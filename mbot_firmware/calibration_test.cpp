// The calibration fit recovers known affine maps; bad files are clear errors.
#include "mbot_firmware/calibration.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace mbot::fw {
namespace {

TEST(CalibrationFit, RecoversSlopesAndInterceptsPerWheelAndDirection) {
  std::vector<SweepPoint> pts;
  for (double d : sweep_duties(0.9, 0.05)) {
    auto speed = [&](double sp, double ip, double sn, double in) {
      if (d > ip) return (d - ip) / sp;
      if (d < in) return (d - in) / sn;
      return 0.0;
    };
    pts.push_back({d, {speed(0.067, 0.066, 0.072, -0.058), speed(0.072, 0.056, 0.065, -0.070)}});
  }
  const auto c = fit_calibration(pts);
  EXPECT_NEAR(c.slope_pos[0], 0.067, 1e-5);
  EXPECT_NEAR(c.intercept_pos[0], 0.066, 1e-5);
  EXPECT_NEAR(c.slope_neg[1], 0.065, 1e-5);
  EXPECT_NEAR(c.intercept_neg[1], -0.070, 1e-5);
  EXPECT_TRUE(c.loaded);
}

TEST(CalibrationFit, AWheelThatNeverMovesIsAnError) {
  std::vector<SweepPoint> pts;
  for (double d : sweep_duties()) pts.push_back({d, {d * 10, 0.0}});
  EXPECT_THROW(fit_calibration(pts), std::runtime_error);
}

TEST(CalibrationFile, RoundTripsAndRejectsMalformedFiles) {
  const auto dir = std::filesystem::temp_directory_path();
  MotorCalibration c;
  c.slope_pos[1] = 0.0711f;
  save_calibration(c, (dir / "cal.toml").string(), "test");
  EXPECT_NEAR(load_calibration((dir / "cal.toml").string()).slope_pos[1], 0.0711f, 1e-6);
  std::ofstream(dir / "bad.toml") << "[left]\nslope_pos = \"x\"\n";
  EXPECT_THROW(load_calibration((dir / "bad.toml").string()), std::runtime_error);
  std::ofstream(dir / "garbage.toml") << "[[[ not toml";
  EXPECT_THROW(load_calibration((dir / "garbage.toml").string()), std::runtime_error);
}

}  // namespace
}  // namespace mbot::fw
