#include "slam/pose_graph.hpp"

#include <ceres/ceres.h>

#include <cmath>
#include <stdexcept>

namespace mbot::slam {
namespace {

template <typename T>
T wrap(const T& a) {
  // atan2(sin, cos): smooth for the automatic derivatives
  return ceres::atan2(ceres::sin(a), ceres::cos(a));
}

struct EdgeCost {
  EdgeCost(const Pose2& rel, const Eigen::Matrix3d& sqrt_info) : rel_(rel), sqrt_info_(sqrt_info) {}
  template <typename T>
  bool operator()(const T* a, const T* b, T* r) const {
    const T dx = b[0] - a[0], dy = b[1] - a[1];
    const T c = ceres::cos(a[2]), s = ceres::sin(a[2]);
    Eigen::Matrix<T, 3, 1> e;
    e(0) = c * dx + s * dy - T(rel_.x);
    e(1) = -s * dx + c * dy - T(rel_.y);
    e(2) = wrap(b[2] - a[2] - T(rel_.theta));
    const Eigen::Matrix<T, 3, 1> w = sqrt_info_.cast<T>() * e;
    r[0] = w(0), r[1] = w(1), r[2] = w(2);
    return true;
  }
  Pose2 rel_;
  Eigen::Matrix3d sqrt_info_;
};

}  // namespace

void PoseGraphOptions::validate() const {
  if (!(huber_scale > 0) || max_iterations < 1 || !(reject_sigma >= 0))
    throw std::invalid_argument(
        "pose graph: huber_scale must be > 0, max_iterations >= 1, reject_sigma >= 0");
}

Eigen::Matrix3d sqrt_information(double sigma_xy, double sigma_theta) {
  if (!(sigma_xy > 0) || !(sigma_theta > 0))
    throw std::invalid_argument("pose graph: standard deviations must be > 0");
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  m(0, 0) = m(1, 1) = 1.0 / sigma_xy;
  m(2, 2) = 1.0 / sigma_theta;
  return m;
}

PoseGraph::PoseGraph(const PoseGraphOptions& o) : o_(o) { o_.validate(); }

int PoseGraph::add_node(const Pose2& initial) {
  poses_.push_back(initial);
  return nodes() - 1;
}

void PoseGraph::add_edge(const GraphEdge& e) {
  if (e.from < 0 || e.to < 0 || e.from >= nodes() || e.to >= nodes() || e.from == e.to)
    throw std::out_of_range("pose graph: an edge between nodes that do not exist");
  edges_.push_back(e);
}

Eigen::Vector3d PoseGraph::error(const GraphEdge& e) const {
  const double a[3] = {pose(e.from).x, pose(e.from).y, pose(e.from).theta};
  const double b[3] = {pose(e.to).x, pose(e.to).y, pose(e.to).theta};
  double r[3];
  EdgeCost(e.relative, e.sqrt_information)(a, b, r);
  return {r[0], r[1], r[2]};
}

OptimizeSummary PoseGraph::solve() {
  OptimizeSummary out;
  if (nodes() < 2 || edges_.empty()) return out;
  std::vector<double> x(poses_.size() * 3);
  for (size_t i = 0; i < poses_.size(); ++i) {
    x[3 * i] = poses_[i].x, x[3 * i + 1] = poses_[i].y, x[3 * i + 2] = poses_[i].theta;
  }
  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  for (const auto& e : edges_) {
    auto* cost = new ceres::AutoDiffCostFunction<EdgeCost, 3, 3, 3>(
        new EdgeCost(e.relative, e.sqrt_information));
    ceres::LossFunction* loss = e.robust ? new ceres::HuberLoss(o_.huber_scale) : nullptr;
    problem.AddResidualBlock(cost, loss, &x[3 * static_cast<size_t>(e.from)],
                             &x[3 * static_cast<size_t>(e.to)]);
  }
  problem.SetParameterBlockConstant(&x[0]);
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  so.max_num_iterations = o_.max_iterations;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  for (size_t i = 0; i < poses_.size(); ++i)
    poses_[i] = {x[3 * i], x[3 * i + 1], wrap_angle(x[3 * i + 2])};
  out.iterations = static_cast<int>(summary.iterations.size());
  out.initial_cost = summary.initial_cost;
  out.final_cost = summary.final_cost;
  out.converged = summary.termination_type == ceres::CONVERGENCE;
  return out;
}

OptimizeSummary PoseGraph::optimize() {
  OptimizeSummary s = solve();
  if (o_.reject_sigma <= 0) return s;
  const size_t before = edges_.size();
  std::erase_if(edges_,
                [&](const GraphEdge& e) { return e.robust && error(e).norm() > o_.reject_sigma; });
  const int rejected = static_cast<int>(before - edges_.size());
  if (rejected > 0) {
    const double initial = s.initial_cost;
    s = solve();
    s.initial_cost = initial;
  }
  s.rejected = rejected;
  return s;
}

}  // namespace mbot::slam
