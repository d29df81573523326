// Motor calibration on the host: PWM sweeps, the affine fit per wheel and direction, and the
// calibration file the firmware loads (TOML).
//
// A sweep holds each duty long enough for the wheel to reach steady speed, measures the speed
// from encoder ticks over a window, and fits duty = slope * omega + intercept by least squares over
// the points that moved (the deadband gives none), separately for forward and reverse.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "mbot_firmware/core/control.hpp"

namespace mbot::fw {

struct SweepPoint {
  double duty;
  double omega[2];  ///< rad/s, left and right
};

struct AffineFit {
  double slope = 0, intercept = 0;
  int points = 0;
};

/// Least-squares duty = slope * omega + intercept over points with |omega| > min_omega.
AffineFit fit_affine(const std::vector<double>& omega, const std::vector<double>& duty,
                     double min_omega = 0.5);

/// Fits one run of sweep points into a calibration (both wheels, both directions).
MotorCalibration fit_calibration(const std::vector<SweepPoint>& sweep);

/// The duties a sweep visits: from -max to +max in steps, both directions, skipping zero.
std::vector<double> sweep_duties(double max_duty = 0.9, double step = 0.05);

/// TOML with [left] and [right] tables of slope_pos, intercept_pos, slope_neg, intercept_neg.
void save_calibration(const MotorCalibration& c, const std::string& path, const std::string& note);
/// Throws std::runtime_error with the file name and the problem.
MotorCalibration load_calibration(const std::string& path);

}  // namespace mbot::fw
