// Timed pose series: interpolation at a time, with a limit on the gap it bridges.
#pragma once

#include <vector>

#include "common/geometry.hpp"

namespace mbot {

/// The pose at time t in a series sorted by utime, interpolated between the samples around it.
/// False when t is outside the series or the samples around it are more than max_gap_us apart.
bool pose_at(const std::vector<TimedPose>& series, int64_t t, Pose2& out, int64_t max_gap_us);

/// Sorts a series by utime (stable: equal times keep their order).
void sort_by_time(std::vector<TimedPose>& series);

}  // namespace mbot
