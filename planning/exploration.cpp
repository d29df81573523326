// Exploration state machine.
#include "planning/exploration.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <utility>

#include "common/atomic_file.hpp"
#include "common/enum_names.hpp"

namespace mbot::planning {

const char* state_name(ExploreState s) {
  using S = ExploreState;
  // clang-format off
  static constexpr EnumName<S> kNames[] = {
      {S::kInitializing, "INITIALIZING"}, {S::kExploring, "EXPLORING_MAP"},
      {S::kReturningHome, "RETURNING_HOME"}, {S::kCompleted, "COMPLETED_EXPLORATION"},
      {S::kFailed, "FAILED_EXPLORATION"}};
  // clang-format on
  return name_of(s, kNames);
}

bool Exploration::path_blocked(const CostGrid& c) const {
  for (size_t i = 1; i < path_.size(); ++i) {
    const double len = distance(path_[i - 1], path_[i]);
    const int steps = std::max(1, static_cast<int>(len / (c.resolution * 0.5)));
    for (int k = 0; k <= steps; ++k) {
      const double t = static_cast<double>(k) / steps;
      const int x = static_cast<int>(std::floor(
          (path_[i - 1].x + t * (path_[i].x - path_[i - 1].x) - c.origin_x) / c.resolution));
      const int y = static_cast<int>(std::floor(
          (path_[i - 1].y + t * (path_[i].y - path_[i - 1].y) - c.origin_y) / c.resolution));
      if (x < 0 || y < 0 || x >= c.width || y >= c.height) return true;
      if (c.distance[static_cast<size_t>(y) * c.width + x] < o_.robot_radius * 0.8) return true;
    }
  }
  return false;
}

double Exploration::remaining_length(const Pose2& pose) const {
  // from the point of the path nearest the robot to the path's end
  if (path_.size() < 2)
    return path_.empty() ? std::hypot(pose.x - tx_, pose.y - ty_) : distance(pose, path_.back());
  double best = std::numeric_limits<double>::infinity(), rest = 0;
  std::vector<double> tail(path_.size(), 0.0);  // length from waypoint i to the end
  for (size_t i = path_.size() - 1; i-- > 0;)
    tail[i] = tail[i + 1] + distance(path_[i], path_[i + 1]);
  for (size_t i = 0; i + 1 < path_.size(); ++i) {
    const double ax = path_[i].x, ay = path_[i].y, dx = path_[i + 1].x - ax,
                 dy = path_[i + 1].y - ay;
    const double len2 = dx * dx + dy * dy;
    const double u =
        len2 > 0 ? std::clamp(((pose.x - ax) * dx + (pose.y - ay) * dy) / len2, 0.0, 1.0) : 0.0;
    const double off = std::hypot(pose.x - ax - u * dx, pose.y - ay - u * dy);
    if (off < best) best = off, rest = (1.0 - u) * std::sqrt(len2) + tail[i + 1];
  }
  return rest;
}

bool Exploration::plan_to(const CostGrid& c, const OccupancyGrid& map, const Pose2& pose, int gx,
                          int gy, ExplorationOutput& out) {
  auto s = nearest_free(c, map.cell_x(pose.x), map.cell_y(pose.y));
  if (s.first < 0) {
    out.message = "robot cell and its neighbourhood are in collision";
    return false;
  }
  AStarOptions ao;
  ao.proximity_weight = o_.proximity_weight;
  ao.band = o_.band;
  ao.exponent = o_.exponent;
  const auto r = astar_.plan(c, s.first, s.second, gx, gy, ao);
  if (!r.found) {
    out.message = r.reason;
    return false;
  }
  path_ = simplify_path(c, r.cells, o_.robot_radius + o_.clearance_margin);
  if (!path_.empty())
    path_.front() = {
        pose.x, pose.y,
        path_.size() > 1 ? std::atan2(path_[1].y - pose.y, path_[1].x - pose.x) : pose.theta};
  out.path = path_;
  out.new_path = true;
  return true;
}

void Exploration::resume(double t0, const Pose2& home) {
  t0_ = t0;
  home_ = home;
  state_ = ExploreState::kExploring;
}

void write_exploration_checkpoint(const std::string& path, double t0, const Pose2& home) {
  write_file_atomically(path, fmt::format("mbot-exploration-checkpoint 1\nt0 {:.9g}\nhome {:.9g} "
                                          "{:.9g} {:.9g}\n",
                                          t0, home.x, home.y, home.theta));
}

std::optional<std::pair<double, Pose2>> read_exploration_checkpoint(const std::string& path,
                                                                    std::string& why) {
  std::ifstream f(path);
  if (!f) {
    why = "no checkpoint " + path;
    return std::nullopt;
  }
  std::string magic, k1, k2;
  double t0 = 0, x = 0, y = 0, th = 0;
  if (!std::getline(f, magic) || magic != "mbot-exploration-checkpoint 1" || !(f >> k1 >> t0) ||
      k1 != "t0" || !(f >> k2 >> x >> y >> th) || k2 != "home" || !std::isfinite(t0) ||
      !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(th) || t0 < 0) {
    why = path + ": not an exploration checkpoint (version 1)";
    return std::nullopt;
  }
  return std::pair{t0, Pose2{x, y, th}};
}

ExplorationCheckpoint::ExplorationCheckpoint(std::string path) : path_(std::move(path)) {
  if (path_.empty() || !std::filesystem::exists(path_)) return;
  std::string why;
  saved_ = read_exploration_checkpoint(path_, why);
  if (!saved_) read_note_ = why + ": starting afresh";
}

ExplorationOutput ExplorationCheckpoint::update(Exploration& ex, const OccupancyGrid& map,
                                                const Pose2& pose, double t,
                                                std::vector<std::string>& notes) {
  if (!read_note_.empty()) notes.push_back(std::exchange(read_note_, {}));
  if (saved_) {
    const auto [t0, home] = *saved_;
    saved_.reset();
    if (t0 <= t && t - t0 < ex.options().max_time_s) {
      ex.resume(t0, home);
      notes.push_back(fmt::format("continuing the run started at t={:.1f} s, home ({:.2f}, {:.2f})",
                                  t0, home.x, home.y));
    } else {
      notes.push_back(
          fmt::format("the checkpoint (t={:.1f} s) is another run's: starting afresh", t0));
    }
  }
  ExplorationOutput out = ex.update(map, pose, t);
  if (!path_.empty() && !written_ && ex.start_time()) {
    written_ = true;
    try {
      write_exploration_checkpoint(path_, *ex.start_time(), ex.home());
    } catch (const std::runtime_error& e) {
      notes.push_back(e.what());
    }
  }
  return out;
}

void ExplorationCheckpoint::remove() const {
  if (!path_.empty()) std::filesystem::remove(path_);
}

ExplorationOutput Exploration::update(const OccupancyGrid& raw_map, const Pose2& pose, double t) {
  ExplorationOutput out;
  if (raw_map.width <= 0 || raw_map.height <= 0 ||
      raw_map.cells.size() != static_cast<size_t>(raw_map.width) * raw_map.height) {
    out.state = state_;
    out.message = "empty or malformed map: waiting for a usable one";
    return out;
  }
  const OccupancyGrid map = fill_ray_gaps(raw_map);
  if (t0_ < 0) t0_ = t, home_ = pose;
  if (state_ == ExploreState::kCompleted || state_ == ExploreState::kFailed) {
    out.state = state_;
    return out;
  }
  if (t - t0_ > o_.max_time_s) {
    state_ = ExploreState::kFailed;
    out.state = state_;
    out.message = "time limit";
    return out;
  }
  if (state_ == ExploreState::kInitializing) {
    if (t - t0_ < o_.init_time_s) {
      out.state = state_;
      return out;
    }
    state_ = ExploreState::kExploring;  // and plan right away
  }
  DistanceGridOptions dopt;
  dopt.robot_radius = o_.robot_radius;
  dopt.unknown_is_obstacle = true;
  const CostGrid c = make_cost_grid(map, dopt);
  if (state_ == ExploreState::kExploring) explore(map, c, pose, t, out);
  if (state_ == ExploreState::kReturningHome) return_home(map, c, pose, t, out);
  out.state = state_;
  if (state_ == ExploreState::kExploring && have_target_)
    out.have_target = true, out.target_x = tx_, out.target_y = ty_;
  if (state_ == ExploreState::kReturningHome || state_ == ExploreState::kCompleted)
    out.have_target = true, out.target_x = home_.x, out.target_y = home_.y;
  return out;
}

void Exploration::explore(const OccupancyGrid& map, const CostGrid& c, const Pose2& pose, double t,
                          ExplorationOutput& out) {
  const bool reached = have_target_ && std::hypot(pose.x - tx_, pose.y - ty_) < o_.reach_tolerance;
  bool stalled = false;  // standing for resend_after_s: the path again, from here
  if (distance(pose, still_pose_) > 0.02 ||
      std::abs(angle_diff(pose.theta, still_pose_.theta)) > 0.05)
    still_pose_ = pose, still_t_ = t;
  if (have_target_) {
    // progress = the rest of the path getting shorter (a path that winds round walls can take
    // the robot away from its goal for a while)
    const double d = remaining_length(pose);
    if (d < best_dist_ - o_.progress_step) best_dist_ = d, progress_t_ = t;
    // standing (not just slow) with a path to follow: its controller has none (restarted, or
    // the path was lost on the way)
    if (t - still_t_ > o_.resend_after_s && t - progress_t_ > o_.resend_after_s &&
        resent_for_ != still_t_ && t - progress_t_ <= o_.progress_timeout_s) {
      resent_for_ = still_t_;
      stalled = true;
    }
    if (t - progress_t_ > o_.progress_timeout_s) {
      blacklist_.push_back({tx_, ty_});
      if (!retried_) no_progress_.push_back({tx_, ty_});
      have_target_ = false;
      out.message = "no progress toward the frontier: blacklisted";
    }
  }
  const bool due = !have_target_ || reached || stalled || t - last_plan_ >= o_.replan_period_s ||
                   path_blocked(c);
  if (!due) return;
  last_plan_ = t;
  auto reach = candidate_frontiers(map, c, pose, out);
  bool planned = false;
  for (const auto& f : reach) {
    const double gx = map.center_x(f.goal.first), gy = map.center_y(f.goal.second);
    if (std::hypot(gx - pose.x, gy - pose.y) < o_.reach_tolerance) {
      // standing at it and it is still a frontier: the sensor cannot clear it from here
      blacklist_.push_back({gx, gy});
      continue;
    }
    const bool same =
        have_target_ && std::hypot(gx - tx_, gy - ty_) < o_.same_target_radius && !reached;
    if (same && !stalled && !path_blocked(c)) {
      planned = true;  // keep following the current path
      break;
    }
    if (plan_to(c, map, pose, f.goal.first, f.goal.second, out)) {
      if (!same)
        best_dist_ = 1e9, progress_t_ = t;
      else  // a replanned path: progress is measured on it from now on, the clock runs on
        best_dist_ = remaining_length(pose);
      tx_ = gx, ty_ = gy, have_target_ = true;
      planned = true;
      break;
    }
    blacklist_.push_back({gx, gy});
  }
  if (!planned && o_.retry_no_progress && !retried_ && !no_progress_.empty()) {
    // one more try for the frontiers given up for lack of progress; a second timeout is final
    retried_ = true;
    std::erase_if(blacklist_, [&](const std::pair<double, double>& b) {
      return std::find(no_progress_.begin(), no_progress_.end(), b) != no_progress_.end();
    });
    out.message = fmt::format("no other frontier left: retrying {} given up for no progress",
                              no_progress_.size());
    no_progress_.clear();
    have_target_ = false;
    last_plan_ = -1e9;  // plan at the next update
    planned = true;
  }
  if (!planned) {
    state_ = ExploreState::kReturningHome;
    have_target_ = false;
    path_.clear();
    last_plan_ = -1e9;
    out.message = "no reachable frontier left: returning home";
  }
}

std::vector<Frontier> Exploration::candidate_frontiers(const OccupancyGrid& map, const CostGrid& c,
                                                       const Pose2& pose,
                                                       ExplorationOutput& out) const {
  FrontierOptions fo;
  fo.min_cells = o_.min_frontier_cells;
  const auto all = find_frontiers(map, fo);
  auto s = nearest_free(c, map.cell_x(pose.x), map.cell_y(pose.y));
  auto reach = s.first >= 0 ? reachable_frontiers(map, c, s.first, s.second, all,
                                                  o_.robot_radius + o_.view_margin)
                            : std::vector<Frontier>{};
  reach.erase(std::remove_if(reach.begin(), reach.end(),
                             [&](const Frontier& f) {
                               const double gx = map.center_x(f.goal.first),
                                            gy = map.center_y(f.goal.second);
                               for (auto [bx, by] : blacklist_)
                                 if (std::hypot(gx - bx, gy - by) < o_.blacklist_radius)
                                   return true;
                               return false;
                             }),
              reach.end());
  out.frontiers = static_cast<int>(reach.size());
  for (const auto& f : reach)
    out.frontier_goals.push_back({map.center_x(f.goal.first), map.center_y(f.goal.second)});
  // nearest first, with a bonus for size
  std::sort(reach.begin(), reach.end(), [&](const Frontier& a, const Frontier& b) {
    return a.travel - o_.size_weight * a.cells.size() < b.travel - o_.size_weight * b.cells.size();
  });
  return reach;
}

void Exploration::return_home(const OccupancyGrid& map, const CostGrid& c, const Pose2& pose,
                              double t, ExplorationOutput& out) {
  const double dh = std::hypot(pose.x - home_.x, pose.y - home_.y);
  if (dh <= o_.home_tolerance) {
    state_ = ExploreState::kCompleted;
    out.message = "home";
  } else if (path_.empty() || t - last_plan_ >= o_.replan_period_s * 3 || path_blocked(c)) {
    last_plan_ = t;
    auto g = nearest_free(c, map.cell_x(home_.x), map.cell_y(home_.y));
    if (g.first < 0 || !plan_to(c, map, pose, g.first, g.second, out)) {
      state_ = ExploreState::kFailed;
      out.message = "cannot plan home: " + out.message;
    } else {
      // finish exactly at home (the last cell center may be up to half a cell away)
      out.path.back() = {home_.x, home_.y, home_.theta};
      path_ = out.path;
    }
  }
}

}  // namespace mbot::planning
