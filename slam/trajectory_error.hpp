// Absolute trajectory error of an estimate against ground truth in another frame (and clock):
// the estimate is aligned to the truth by the rigid 2D transform that best fits the positions
// (least squares, as the ATE of Sturm et al. 2012); a robot that hardly moves does not fix that
// rotation through its positions, so it is taken from the headings instead.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "common/geometry.hpp"
#include "slam/pose_graph.hpp"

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

/// The loop closures of a pose graph against ground truth: a closure is false when the relative
/// pose it measured differs from the true one by more than max_xy (m) or max_theta (rad).
struct ClosureTruth {
  int closures = 0;        ///< loop-closure (robust) edges with truth at both ends
  int false_closures = 0;  ///< of them, wrong by more than the limits
  double mean_err_m = 0, max_err_m = 0, max_err_rad = 0;
  std::vector<int64_t> false_at;  ///< the newer node's time of each false closure
};

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ClosureTruth, closures, false_closures, mean_err_m, max_err_m,
                                   max_err_rad)

/// node_times: the graph's node times (estimate clock); truth in any frame (relative poses do not
/// depend on it), offset: estimate clock -> truth clock (us).
ClosureTruth check_closures(const PoseGraph& graph, const std::vector<int64_t>& node_times,
                            const std::vector<TimedPose>& truth, int64_t offset,
                            double max_xy = 0.1, double max_theta = 0.05);

}  // namespace mbot::slam
