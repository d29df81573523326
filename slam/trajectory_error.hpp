// Absolute trajectory error of an estimate against ground truth in another frame (and clock):
// the estimate is aligned to the truth by the rigid 2D transform that best fits the positions
// (least squares, as the ATE of Sturm et al. 2012); a robot that hardly moves does not fix that
// rotation through its positions, so it is taken from the headings instead.
#pragma once

#include <vector>

#include "common/geometry.hpp"

namespace mbot::slam {

struct TrajectoryError {
  int n = 0;  ///< estimate poses with ground truth at their time
  double pos_rms = 0, pos_max = 0, pos_min = 0, pos_std = 0;  ///< m
  double hd_rms = 0, hd_max = 0, hd_min = 0, hd_std = 0;      ///< deg
  bool rotation_from_headings = false;
};

/// offset: estimate clock -> truth clock (us). Truth is interpolated over gaps up to 0.3 s.
TrajectoryError trajectory_error(const std::vector<TimedPose>& estimate,
                                 const std::vector<TimedPose>& truth, int64_t offset);

}  // namespace mbot::slam
