// Aligning two clocks from the same rotation seen by two sensors: the offset that best matches the
// yaw rate of a robot-clock heading series to that of a reference-clock series (least squares over
// a search window). Used to compare robot-clock estimates with logging-computer TRUE_POSE.
#pragma once

#include <cstdint>
#include <vector>

#include "common/geometry.hpp"

namespace mbot {

struct HeadingSample {
  int64_t utime;
  double theta;
};

/// Returns the offset d (us) such that reference_time = robot_time + d, searched in
/// [coarse - window, coarse + window] with the given step. Yaw rates are taken over rate_dt_us.
int64_t refine_clock_offset(const std::vector<HeadingSample>& robot,
                            const std::vector<HeadingSample>& reference, int64_t coarse,
                            int64_t window = 500'000, int64_t step = 5'000,
                            int64_t rate_dt_us = 100'000);

/// What a log says about two clocks: (log time - utime) of the robot's messages and of the
/// reference's (TRUE_POSE), and the heading each saw.
struct ClockSamples {
  std::vector<double> robot_lag, reference_lag;
  std::vector<HeadingSample> robot_heading, reference_heading;
};
/// Robot clock -> reference clock offset (reference_time = robot_time + offset): the difference
/// of the two median lags (0 without robot messages; it contains the transport latency), refined
/// by yaw-rate matching when the reference has headings. Zero when both share a clock (our
/// simulator); ~0.2-0.3 s in the course logs.
int64_t align_clocks(const ClockSamples& s);

/// The factor that takes logged gyro z rates (HeadingSample::theta holds the rate) to rad/s:
/// pi/180 when the integrated |rate| matches the reference's total rotation better in deg/s (the
/// course firmware logs deg/s) than in rad/s (ours), else 1.
double gyro_scale_to_rad(const std::vector<HeadingSample>& rates,
                         const std::vector<HeadingSample>& reference_heading);

/// Integrates gyro z rates (times scale) into a heading series starting at 0.
std::vector<HeadingSample> integrate_gyro(const std::vector<HeadingSample>& rates, double scale);

}  // namespace mbot
