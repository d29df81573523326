// Odometry drift: how far an odometry's motion is from the truth's, absolutely (final and mean
// position error from the start) and over stretches of driving (the relative error over every
// 1 m of path), so that routes of different length and shape compare: a real log against the
// simulator driving its route. Also the gyro's scale error, measured on a log. Pure library.
#pragma once

#include <vector>

#include "common/clock_align.hpp"
#include "common/geometry.hpp"

namespace mbot::evals {

struct DriftStats {
  double path_m = 0;  ///< true path length
  double final_pos_err_m = 0, mean_pos_err_m = 0, mean_heading_err_deg = 0;
  double final_heading_err_deg = 0;
  /// Distance of the odometry's position from the true path (the polyline, not the true pose at
  /// the same instant): free of the ground truth's timing errors, which a real log has.
  double mean_path_dev_m = 0, max_path_dev_m = 0;
  double per_m_pct = 0;          ///< mean translation error over window_m stretches, % of window
  double heading_deg_per_m = 0;  ///< mean heading error over the same stretches, per metre
  int windows = 0;               ///< stretches measured (0: the path is shorter than one)
};

/// truth and odo are the same instants, both relative to the start. Throws
/// std::invalid_argument when their sizes differ.
DriftStats drift_stats(const std::vector<Pose2>& truth, const std::vector<Pose2>& odo,
                       double window_m = 1.0);

/// The gyro's scale error (integrated rate / true rotation, 1 = none): its rates (rad/s, robot
/// clock) against the true heading (robot clock), its bias taken as the mean rate before the
/// truth first turns by more than 1 deg. 0 when the truth turns less than 90 deg.
double gyro_scale_error(const std::vector<HeadingSample>& rates,
                        const std::vector<HeadingSample>& truth_heading);

/// Odometry totals against the truth's (encoder / truth): the path length, each sampled every
/// sample_s (the ground truth's jitter would lengthen a densely sampled path), and the unwrapped
/// heading change. 0 where the truth did not move or turn.
struct OdometryScales {
  double distance = 0, heading = 0;
};
OdometryScales odometry_scales(const std::vector<double>& t_s, const std::vector<Pose2>& truth,
                               const std::vector<Pose2>& odo, double sample_s = 0.5);

}  // namespace mbot::evals
