// Scan-to-map matching: a correlative search (Olson, "Real-Time Correlative Scan Matching", ICRA
// 2009) over a window of (x, y, theta) on the likelihood field, then Gauss-Newton refinement on the
// bilinear distance field (as Hector SLAM does) for sub-cell accuracy. Returns the pose and a
// covariance from the refinement's Hessian, used as the particle filter's proposal.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "common/geometry.hpp"
#include "slam/likelihood_field.hpp"
#include "slam/scan.hpp"

namespace mbot::slam {

struct MatcherOptions {
  double window_xy = 0.20;     ///< m, half-width of the search
  double window_theta = 0.15;  ///< rad
  double step_xy = 0.02;       ///< m, coarse search step
  double step_theta = 0.01;    ///< rad
  int gauss_newton_iterations = 10;
  double min_inlier_fraction = 0.5;  ///< of points within 2 cells of an obstacle, to accept
  int max_points = 200;              ///< beams used (evenly subsampled)
  double beam_correlation = 8.0;  ///< as the particle filter's: beams per independent measurement
  /// Motion prior around the guess (std): a constant part plus a part per m / rad of motion since
  /// the last match. It keeps the search from sliding along featureless corridors. Defaults: an
  /// MBot-class robot (encoders fused with a gyro); CARMEN replays use 0.05 / 0.2 / 0.03 / 0.2
  /// (Intel's odometry is far worse), the simulator 0.002 / 0.01 / 0.002 / 0.02 (docs/slam.md).
  double prior_xy = 0.01, prior_xy_per_m = 0.05, prior_theta = 0.01, prior_theta_per_rad = 0.1;
  /// The Gauss-Newton refinement minimizes the same objective as the search (likelihood field
  /// with the beam correlation, plus the motion prior), and the covariance includes the prior's
  /// information, so a direction the scan cannot see (along a corridor) follows odometry instead
  /// of drifting. false: the data term alone (unit weight), as before.
  bool prior_in_refinement = true;
  void validate() const;
};

struct MatchResult {
  Pose2 pose;
  double inlier_fraction = 0;
  double mean_dist = 0;
  bool ok = false;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity() * 1e-2;
};

/// points: beam endpoints (hits only) in the robot frame at the guess.
/// motion_xy / motion_theta: the odometry motion since the previous match (scales the prior).
MatchResult match_scan(const LikelihoodField& field, const std::vector<BeamPoint>& points,
                       const Pose2& guess, const MatcherOptions& o, double motion_xy = 0.0,
                       double motion_theta = 0.0);

}  // namespace mbot::slam
