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

}  // namespace mbot
