// A 2D pose graph (nodes: robot poses; edges: measured relative poses with their information),
// optimized by Ceres: sequential edges from the front end, loop-closure edges from the submap
// matcher under a robust (Huber) loss, the first node held fixed. The residual is the usual one
// (Ceres' slam/pose_graph_2d example): R_a^T (p_b - p_a) - t_ab and wrap(theta_b - theta_a -
// theta_ab), whitened by the edge's square-root information.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "common/geometry.hpp"

namespace mbot::slam {

struct GraphEdge {
  int from = 0, to = 0;
  Pose2 relative;  ///< the pose of `to` in the frame of `from`
  Eigen::Matrix3d sqrt_information = Eigen::Matrix3d::Identity();
  bool robust = false;  ///< a loop closure: Huber loss
};

struct PoseGraphOptions {
  double huber_scale = 1.0;  ///< in whitened units (standard deviations)
  int max_iterations = 50;
  /// After optimizing, robust edges whose whitened error is still above this are taken out and the
  /// graph optimized again (a closure the rest of the graph disagrees with). 0 = keep all.
  double reject_sigma = 5.0;
  void validate() const;
};

struct OptimizeSummary {
  int iterations = 0;
  double initial_cost = 0, final_cost = 0;
  int rejected = 0;  ///< robust edges taken out (see reject_sigma)
  bool converged = false;
};

/// sqrt information of independent x, y, theta standard deviations.
Eigen::Matrix3d sqrt_information(double sigma_xy, double sigma_theta);

class PoseGraph {
 public:
  explicit PoseGraph(const PoseGraphOptions& o = {});
  int add_node(const Pose2& initial);
  /// Throws std::out_of_range for a node that does not exist.
  void add_edge(const GraphEdge& e);
  int nodes() const { return static_cast<int>(poses_.size()); }
  const Pose2& pose(int i) const { return poses_.at(static_cast<size_t>(i)); }
  void set_pose(int i, const Pose2& p) { poses_.at(static_cast<size_t>(i)) = p; }
  const std::vector<GraphEdge>& edges() const { return edges_; }
  /// Whitened error of an edge at the current poses.
  Eigen::Vector3d error(const GraphEdge& e) const;
  /// Optimizes all nodes (the first fixed); poses() are updated.
  OptimizeSummary optimize();

 private:
  OptimizeSummary solve();
  PoseGraphOptions o_;
  std::vector<Pose2> poses_;
  std::vector<GraphEdge> edges_;
};

}  // namespace mbot::slam
