// RTR and smooth path following.
#include "motion_controller/path_follower.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "common/enum_names.hpp"

namespace mbot::control {

void FollowerOptions::validate() const {
  auto pos = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("controller option ") + name + " must be > 0");
  };
  pos(kp_forward, "kp_forward");
  pos(kp_turn, "kp_turn");
  pos(max_v, "max_v");
  pos(max_w, "max_w");
  pos(pos_tolerance, "pos_tolerance");
  pos(turn_tolerance, "turn_tolerance");
  pos(heading_tolerance, "heading_tolerance");
  pos(lookahead, "lookahead");
  if (min_v < 0 || min_v > max_v)
    throw std::invalid_argument("controller option min_v must be in [0, max_v]");
  if (min_w < 0 || min_w > max_w)
    throw std::invalid_argument("controller option min_w must be in [0, max_w]");
  guard.validate();
}

const char* phase_name(Phase p) {
  // clang-format off
  static constexpr EnumName<Phase> kNames[] = {
      {Phase::kIdle, "idle"}, {Phase::kTurn, "turn"}, {Phase::kDrive, "drive"},
      {Phase::kFinalTurn, "final_turn"}, {Phase::kDone, "done"}};
  // clang-format on
  return name_of(p, kNames);
}

PathFollower::PathFollower(const FollowerOptions& o) : o_(o) { o_.validate(); }

void PathFollower::set_path(const std::vector<Pose2>& path) {
  path_ = path;
  idx_ = 0;
  seg_ = 0;
  carrot_.reset();
  phase_ = path_.empty() ? Phase::kIdle : Phase::kTurn;
}

Command PathFollower::turn_to(double err) const {
  double w = std::clamp(o_.kp_turn * err, -o_.max_w, o_.max_w);
  if (std::abs(w) < o_.min_w) w = std::copysign(o_.min_w, err);
  return {0.0, w};
}

Command PathFollower::update(const Pose2& pose) {
  if (phase_ == Phase::kIdle || phase_ == Phase::kDone) return {};
  return o_.mode == Mode::kRtr ? update_rtr(pose) : update_smooth(pose);
}

Command PathFollower::update_rtr(const Pose2& pose) {
  for (int guard = 0; guard < 4; ++guard) {
    if (idx_ >= path_.size()) {
      phase_ = Phase::kDone;
      return {};
    }
    const Pose2& wp = path_[idx_];
    const double dx = wp.x - pose.x, dy = wp.y - pose.y;
    const double dist = std::hypot(dx, dy);
    const double bearing = angle_diff(std::atan2(dy, dx), pose.theta);
    const bool last = idx_ + 1 == path_.size();
    switch (phase_) {
      case Phase::kTurn:
        if (dist < o_.pos_tolerance) {
          phase_ = Phase::kFinalTurn;
          continue;
        }
        if (std::abs(bearing) < o_.turn_tolerance) {
          phase_ = Phase::kDrive;
          continue;
        }
        return turn_to(bearing);
      case Phase::kDrive: {
        // Along-track distance: stop when the waypoint is reached or passed.
        const double along = dist * std::cos(bearing);
        if (dist < o_.pos_tolerance || along < 0.0) {
          phase_ = Phase::kFinalTurn;
          continue;
        }
        if (std::abs(bearing) > o_.drive_realign) {
          phase_ = Phase::kTurn;
          continue;
        }
        double v = std::clamp(o_.kp_forward * along, o_.min_v, o_.max_v);
        const double w = std::clamp(o_.kp_turn * bearing, -o_.max_w, o_.max_w);
        return {v, w};
      }
      case Phase::kFinalTurn: {
        const bool turn = o_.final_heading && (last || true);
        const double err = angle_diff(wp.theta, pose.theta);
        if (!turn || std::abs(err) < o_.heading_tolerance) {
          ++idx_;
          phase_ = idx_ >= path_.size() ? Phase::kDone : Phase::kTurn;
          if (phase_ == Phase::kDone) return {};
          continue;
        }
        return turn_to(err);
      }
      default:
        return {};
    }
  }
  return {};
}

std::optional<Pose2> PathFollower::target() const {
  if (done() || path_.empty()) return std::nullopt;
  if (o_.mode == Mode::kSmooth && carrot_ && phase_ != Phase::kFinalTurn) return carrot_;
  return path_[std::min(idx_, path_.size() - 1)];
}

Command PathFollower::update_smooth(const Pose2& pose) {
  if (path_.size() == 1) {  // nothing to pursue: behave like RTR on the single point
    return update_rtr(pose);
  }
  const Pose2& goal = path_.back();
  const double dgoal = std::hypot(goal.x - pose.x, goal.y - pose.y);
  if (phase_ == Phase::kFinalTurn) {
    const double err = angle_diff(goal.theta, pose.theta);
    if (!o_.final_heading || std::abs(err) < o_.heading_tolerance) {
      phase_ = Phase::kDone;
      idx_ = path_.size();
      return {};
    }
    return turn_to(err);
  }
  if (dgoal < o_.pos_tolerance) {
    phase_ = Phase::kFinalTurn;
    return update_smooth(pose);
  }
  // Advance the segment index to the projection of the robot.
  while (seg_ + 2 < path_.size()) {
    const Pose2 &a = path_[seg_], &b = path_[seg_ + 1];
    const double sx = b.x - a.x, sy = b.y - a.y, l2 = sx * sx + sy * sy;
    const double t = l2 > 0 ? ((pose.x - a.x) * sx + (pose.y - a.y) * sy) / l2 : 1.0;
    if (t < 1.0) break;
    ++seg_;
  }
  idx_ = seg_ + 1;
  // Carrot: walk the lookahead distance along the path from the projection.
  const Pose2 &a = path_[seg_], &b = path_[seg_ + 1];
  double sx = b.x - a.x, sy = b.y - a.y, l = std::hypot(sx, sy);
  double t =
      l > 0 ? std::clamp(((pose.x - a.x) * sx + (pose.y - a.y) * sy) / (l * l), 0.0, 1.0) : 1.0;
  double px = a.x + t * sx, py = a.y + t * sy, remain = o_.lookahead;
  size_t s = seg_;
  double cx = px, cy = py;
  while (true) {
    const Pose2& e = path_[s + 1];
    const double d = std::hypot(e.x - cx, e.y - cy);
    if (d >= remain || s + 2 >= path_.size()) {
      const double u = d > 0 ? std::min(1.0, remain / d) : 1.0;
      cx += u * (e.x - cx);
      cy += u * (e.y - cy);
      break;
    }
    remain -= d;
    cx = e.x;
    cy = e.y;
    ++s;
  }
  carrot_ = Pose2{cx, cy, 0.0};
  const double bearing = angle_diff(std::atan2(cy - pose.y, cx - pose.x), pose.theta);
  if (std::abs(bearing) > o_.drive_realign) return turn_to(bearing);  // face the path first
  const double ld = std::max(1e-3, std::hypot(cx - pose.x, cy - pose.y));
  const double curvature = 2.0 * std::sin(bearing) / ld;
  double v = std::clamp(o_.kp_forward * dgoal, o_.min_v, o_.max_v);
  // Slow down in tight turns so the angular cap is respected.
  if (std::abs(curvature) * v > o_.max_w) v = o_.max_w / std::abs(curvature);
  const double w = std::clamp(v * curvature, -o_.max_w, o_.max_w);
  return {v, w};
}

double distance_to_path(const std::vector<Pose2>& path, double x, double y) {
  if (path.empty()) return 0.0;
  if (path.size() == 1) return std::hypot(path[0].x - x, path[0].y - y);
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const Pose2 &a = path[i], &b = path[i + 1];
    const double sx = b.x - a.x, sy = b.y - a.y, l2 = sx * sx + sy * sy;
    const double t = l2 > 0 ? std::clamp(((x - a.x) * sx + (y - a.y) * sy) / l2, 0.0, 1.0) : 0.0;
    best = std::min(best, std::hypot(a.x + t * sx - x, a.y + t * sy - y));
  }
  return best;
}

void PoseSource::on_odometry(const Pose2& p, int64_t utime) {
  odom_ = p;
  odom_utime_ = utime;
  have_odom_ = true;
}

void PoseSource::on_slam(const Pose2& p, int64_t utime) {
  slam_ = p;
  slam_utime_ = utime;
  have_slam_ = true;
  // The SLAM pose corresponds to the odometry at about the same time: store the correction.
  if (have_odom_) map_from_odom_ = compose(p, inverse(odom_));
}

bool PoseSource::pose(int64_t now, Pose2& out) const {
  if (!odom_fresh(now)) {
    if (slam_fresh(now)) {
      out = slam_;
      return true;
    }
    return false;
  }
  out = compose(map_from_odom_, odom_);
  return true;
}

}  // namespace mbot::control
