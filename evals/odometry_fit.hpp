// Odometry geometry from a real log: meters per tick of each wheel and the effective track,
// fitted by robust least squares from encoder increments against ground-truth increments over
// 0.2 s windows (docs/real-data.md). Straight runs alone cannot separate the two wheels, so the
// fit has two steps: (1) one scale k: ds = k (dl + dr) / 2; (2) dth = c1 k (dr - dl) +
// c2 k (dr + dl), so track = 1 / c1 and the wheel mismatch eps = c2 / c1 (kl = k (1 - eps),
// kr = k (1 + eps)). Each step drops the windows with residuals above 3x the median (mocap
// dropouts, slip).
#pragma once

#include <vector>

#include "common/geometry.hpp"

namespace mbot::evals {

struct EncoderSample {
  int64_t utime;
  int64_t left, right;  ///< cumulative ticks
};

struct OdometryGeometry {
  double left_m_per_tick = 0, right_m_per_tick = 0, track_m = 0;
};

/// truth: ground truth sorted by time, in the encoders' clock shifted by offset (truth time =
/// encoder time + offset). Throws std::runtime_error when the robot did not move or turn enough.
OdometryGeometry fit_odometry_geometry(const std::vector<EncoderSample>& enc,
                                       const std::vector<TimedPose>& truth, int64_t offset);

}  // namespace mbot::evals
