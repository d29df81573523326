// Absolute trajectory error of an estimate against ground truth in another frame (and clock):
// the estimate is aligned to the truth by the rigid 2D transform that best fits the positions
// (least squares, as the ATE of Sturm et al. 2012); a robot that hardly moves does not fix that
// rotation through its positions, so it is taken from the headings instead.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "common/geometry.hpp"

namespace mbot::slam {

struct TrajectoryError {
  int n = 0;  ///< estimate poses with ground truth at their time
  double pos_rms_m = 0, pos_max_m = 0, pos_min_m = 0, pos_std_m = 0;
  double heading_rms_deg = 0, heading_max_deg = 0, heading_min_deg = 0, heading_std_deg = 0;
  bool rotation_from_headings = false;
};

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(TrajectoryError, n, pos_rms_m, pos_max_m, pos_min_m, pos_std_m,
                                   heading_rms_deg, heading_max_deg, heading_min_deg,
                                   heading_std_deg)

/// offset: estimate clock -> truth clock (us). Truth is interpolated over gaps up to 0.3 s.
TrajectoryError trajectory_error(const std::vector<TimedPose>& estimate,
                                 const std::vector<TimedPose>& truth, int64_t offset);

}  // namespace mbot::slam
