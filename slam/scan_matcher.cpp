// Correlative search + Gauss-Newton refinement.
#include "slam/scan_matcher.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

namespace mbot::slam {

void MatcherOptions::validate() const {
  if (!(window_xy >= 0) || !(window_theta >= 0) || !(step_xy > 0) || !(step_theta > 0) ||
      max_points < 3)
    throw std::invalid_argument("scan matcher: windows must be >= 0, steps > 0, max_points >= 3");
  if (!(prior_xy > 0) || !(prior_theta > 0) || !(prior_xy_per_m >= 0) ||
      !(prior_theta_per_rad >= 0) ||
      !std::isfinite(prior_xy + prior_theta + prior_xy_per_m + prior_theta_per_rad))
    throw std::invalid_argument(
        "scan matcher: the motion prior's stds must be > 0 (per m / per rad parts >= 0)");
}

namespace {

/// For each rotation, rotate once, then slide over translations; the best score plus the motion
/// prior (sxy, sth: its stds).
Pose2 correlative_search(const LikelihoodField& field, const std::vector<Eigen::Vector2f>& pts,
                         const Pose2& guess, const MatcherOptions& o, double inv_corr, double sxy,
                         double sth) {
  const int nt = static_cast<int>(std::round(o.window_theta / o.step_theta));
  const int nx = static_cast<int>(std::round(o.window_xy / o.step_xy));
  double best = -1e300;
  Pose2 best_pose = guess;
  std::vector<Eigen::Vector2f> rot(pts.size());
  for (int it = -nt; it <= nt; ++it) {
    const double th = guess.theta + it * o.step_theta;
    const float c = static_cast<float>(std::cos(th)), s = static_cast<float>(std::sin(th));
    for (size_t i = 0; i < pts.size(); ++i)
      rot[i] = {c * pts[i].x() - s * pts[i].y(), s * pts[i].x() + c * pts[i].y()};
    for (int ix = -nx; ix <= nx; ++ix) {
      const float tx = static_cast<float>(guess.x + ix * o.step_xy);
      for (int iy = -nx; iy <= nx; ++iy) {
        const float ty = static_cast<float>(guess.y + iy * o.step_xy);
        float sc = 0;
        for (const auto& p : rot) sc += field.score(p.x() + tx, p.y() + ty);
        const double ex = ix * o.step_xy, ey = iy * o.step_xy, et = it * o.step_theta;
        const double prior = -0.5 * (ex * ex + ey * ey) / (sxy * sxy) - 0.5 * et * et / (sth * sth);
        const double total = sc * inv_corr + prior;
        if (total > best) best = total, best_pose = {tx, ty, th};
      }
    }
  }
  return best_pose;
}

/// Gauss-Newton from the search's optimum; H: the last iteration's data information. The result
/// falls back to the optimum when the refinement wanders more than two search steps from it.
Eigen::Vector3d refine(const LikelihoodField& field, const std::vector<Eigen::Vector2f>& pts,
                       const Pose2& guess, const Pose2& best_pose, const MatcherOptions& o,
                       double w, const Eigen::Matrix3d& prior_info, Eigen::Matrix3d& H) {
  Eigen::Vector3d x(best_pose.x, best_pose.y, best_pose.theta);
  const double cap = 2.0 * field.resolution() * 2.0;  // ignore points far from any obstacle
  for (int iter = 0; iter < o.gauss_newton_iterations; ++iter) {
    H.setZero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    const double c = std::cos(x.z()), s = std::sin(x.z());
    int used = 0;
    for (const auto& p : pts) {
      const double wx = x.x() + c * p.x() - s * p.y(), wy = x.y() + s * p.x() + c * p.y();
      double dx, dy;
      const double d = field.distance(wx, wy, &dx, &dy);
      if (d > cap) continue;
      Eigen::Vector3d J(dx, dy, dx * (-s * p.x() - c * p.y()) + dy * (c * p.x() - s * p.y()));
      H += J * J.transpose();
      g += J * d;
      ++used;
    }
    if (used < 10) break;
    const Eigen::Vector3d off(x.x() - guess.x, x.y() - guess.y, angle_diff(x.z(), guess.theta));
    const Eigen::Matrix3d A = w * H + prior_info + Eigen::Matrix3d::Identity() * 1e-6;
    const Eigen::Vector3d step = A.ldlt().solve(w * g + prior_info * off);
    x -= step;
    if (step.head<2>().norm() < 1e-5 && std::abs(step.z()) < 1e-5) break;
  }
  // keep the refinement only if it stays near the correlative optimum
  if (std::hypot(x.x() - best_pose.x, x.y() - best_pose.y) > 2 * o.step_xy ||
      std::abs(angle_diff(x.z(), best_pose.theta)) > 2 * o.step_theta)
    x = Eigen::Vector3d(best_pose.x, best_pose.y, best_pose.theta);
  return x;
}

}  // namespace

MatchResult match_scan(const LikelihoodField& field, const std::vector<BeamPoint>& all,
                       const Pose2& guess, const MatcherOptions& o, double motion_xy,
                       double motion_theta) {
  MatchResult r;
  r.pose = guess;
  std::vector<Eigen::Vector2f> pts;
  size_t hits = 0;
  for (const auto& b : all) hits += b.hit;
  const size_t stride = std::max<size_t>(1, hits / static_cast<size_t>(o.max_points));
  size_t k = 0;
  for (const auto& b : all) {
    if (!b.hit) continue;
    if (k++ % stride == 0) pts.emplace_back(b.x, b.y);
  }
  if (pts.size() < 10 || field.empty() || field.occupied_cells() == 0) return r;

  const double sxy = o.prior_xy + o.prior_xy_per_m * motion_xy;
  const double sth = o.prior_theta + o.prior_theta_per_rad * std::abs(motion_theta);
  const double inv_corr =
      1.0 / std::max(1.0, o.beam_correlation) * (static_cast<double>(hits) / pts.size());
  // 1) correlative search
  const Pose2 best_pose = correlative_search(field, pts, guess, o, inv_corr, sxy, sth);
  // 2) Gauss-Newton on the sum of squared (bilinear) distances, weighted like the search's score,
  // plus the motion prior around the guess.
  const double w = o.prior_in_refinement ? inv_corr / (field.sigma() * field.sigma()) : 1.0;
  Eigen::Matrix3d prior_info = Eigen::Matrix3d::Zero();
  if (o.prior_in_refinement)
    prior_info.diagonal() << 1 / (sxy * sxy), 1 / (sxy * sxy), 1 / (sth * sth);
  Eigen::Matrix3d H = Eigen::Matrix3d::Identity();
  Eigen::Vector3d x = refine(field, pts, guess, best_pose, o, w, prior_info, H);

  r.pose = {x.x(), x.y(), wrap_angle(x.z())};
  // quality
  const double c = std::cos(r.pose.theta), s = std::sin(r.pose.theta);
  int inl = 0;
  double sum = 0;
  for (const auto& p : pts) {
    const double d =
        field.distance(r.pose.x + c * p.x() - s * p.y(), r.pose.y + s * p.x() + c * p.y());
    sum += d;
    inl += d < 2 * field.resolution();
  }
  r.inlier_fraction = static_cast<double>(inl) / pts.size();
  r.mean_dist = sum / pts.size();
  r.ok = r.inlier_fraction >= o.min_inlier_fraction;
  const double sigma2 = std::max(1e-6, r.mean_dist * r.mean_dist);
  // the data term's spread as measured (mean distance of the points), plus the prior's information
  Eigen::Matrix3d cov =
      (H / sigma2 + prior_info + Eigen::Matrix3d::Identity() * (1e-3 / sigma2)).inverse();
  r.covariance = cov;
  return r;
}

}  // namespace mbot::slam
