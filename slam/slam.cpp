// SLAM pipeline.
#include "slam/slam.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mbot::slam {

void SlamOptions::validate() const {
  mapper.validate();
  pf.validate();
  field.validate();
  matcher.validate();
  graph.validate();
  global_search.validate();
  if (!(resolution > 0) || !(map_size_x > 0) || !(map_size_y > 0) ||
      map_size_x / resolution > 20000 || map_size_y / resolution > 20000)
    throw std::invalid_argument("SLAM map size/resolution out of range");
  if (field_window < 0 || !(score_range >= 0) || update_min_xy < 0 || update_min_theta < 0)
    throw std::invalid_argument("SLAM thresholds must be >= 0");
  if (!(home_relocalize_radius >= 0) || !(home_relocalize_min_inliers >= 0) ||
      home_relocalize_min_inliers > 1)
    throw std::invalid_argument("SLAM home relocalization radius >= 0, min inliers in [0, 1]");
  if (!(proposal_inflation > 0) || !std::isfinite(proposal_inflation))
    throw std::invalid_argument("SLAM proposal inflation must be > 0");
}

void SlamOptions::fit_map_to(const OccupancyGrid& g) {
  resolution = g.resolution;
  map_size_x = g.size_x(), map_size_y = g.size_y();
  map_origin_x = g.origin_x, map_origin_y = g.origin_y;
}

namespace {
/// The derived settings, filled in this one place: the particle filter scores beams out to the
/// score range (by default the mapper's range).
SlamOptions derived(SlamOptions o) {
  o.pf.max_range = o.score_range > 0 ? o.score_range : o.mapper.max_range;
  return o;
}
}  // namespace

Slam::Slam(const SlamOptions& o) : o_(derived(o)), mapper_(o_.mapper), pf_(o_.pf), rng_(o_.seed) {
  o_.validate();
  map_ = OccupancyGrid(static_cast<int>(std::lround(o.map_size_x / o.resolution)),
                       static_cast<int>(std::lround(o.map_size_y / o.resolution)), o.resolution,
                       o.map_origin_x, o.map_origin_y, 0);
  pose_ = o.initial_pose;
  if (o_.mode == Mode::kFull && o_.graph.enabled)
    graph_ = std::make_unique<GraphBackend>(o_.graph, map_, o_.mapper);
}

void Slam::set_map(const OccupancyGrid& m) {
  if (m.width <= 0 || m.height <= 0 || m.cells.size() != static_cast<size_t>(m.width) * m.height)
    throw std::invalid_argument("localization map is empty or inconsistent");
  map_ = m;
  field_.build(map_, o_.field);
  field_whole_ = true;
  if (field_.occupied_cells() == 0)
    throw std::invalid_argument("localization map has no occupied cells");
}

void Slam::restart_global() {
  o_.global_localization = true;
  started_ = false;
}

void Slam::add_odometry(int64_t utime, const Pose2& p) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.theta)) return;
  if (!odom_.empty() && utime <= odom_.back().utime) {
    if (utime == odom_.back().utime) odom_.back().pose = p;
    return;  // out of order: ignore
  }
  odom_.push_back({utime, p});
  while (odom_.size() > 4000) odom_.pop_front();
}

bool Slam::odom_at(int64_t t, Pose2& out) const {
  if (odom_.empty()) return false;
  if (t <= odom_.front().utime) {
    out = odom_.front().pose;
    return t >= odom_.front().utime - 200'000;  // allow a little extrapolation at the start
  }
  if (t >= odom_.back().utime) {
    out = odom_.back().pose;
    return t - odom_.back().utime <= 200'000;
  }
  auto it = std::lower_bound(odom_.begin(), odom_.end(), t,
                             [](const TimedPose& a, int64_t x) { return a.utime < x; });
  const auto& b = *it;
  const auto& a = *(it - 1);
  out = interpolate(a.pose, a.utime, b.pose, b.utime, t);
  return true;
}

bool Slam::odometry_covers(const LaserScan& s) const {
  const int64_t end = s.times.empty() ? s.utime : std::max(s.utime, s.times.back());
  return !odom_.empty() && odom_.back().utime >= end;
}

void Slam::rebuild_field(const Pose2& c) {
  if (++since_rebuild_ < o_.field_rebuild_every &&
      distance(c, field_center_) < o_.field_rebuild_dist)
    return;
  since_rebuild_ = 0;
  field_center_ = c;
  if (o_.field_window <= 0) {
    field_.build(map_, o_.field);
    return;
  }
  const int half = static_cast<int>(o_.field_window / 2 / map_.resolution);
  field_.build(map_, o_.field, map_.cell_x(c.x) - half, map_.cell_y(c.y) - half, 2 * half,
               2 * half);
}

void Slam::map_scan(const std::vector<BeamPoint>& beams) {
  mapper_.update(map_, pose_, beams, frozen_.empty() ? nullptr : &frozen_);
  if (o_.freeze_after_scans > 0 && !graph_ && frozen_.empty() &&
      processed_ + 1 >= o_.freeze_after_scans) {
    frozen_.assign(map_.cells.size(), 0);
    for (size_t i = 0; i < map_.cells.size(); ++i)
      frozen_[i] = std::abs(static_cast<int>(map_.cells[i])) >= o_.freeze_min_abs;
    build_home_field();
  }
}

void Slam::build_home_field() {
  if (o_.home_relocalize_radius <= 0 || frozen_.empty()) return;
  OccupancyGrid home = map_;
  for (size_t i = 0; i < home.cells.size(); ++i)
    if (!frozen_[i]) home.cells[i] = 0;
  const int half =
      static_cast<int>((o_.home_relocalize_radius + o_.mapper.max_range) / map_.resolution);
  home_field_.build(home, o_.field, map_.cell_x(o_.initial_pose.x) - half,
                    map_.cell_y(o_.initial_pose.y) - half, 2 * half, 2 * half);
}

Slam::State Slam::state() const {
  return {last_utime_, pose_, last_odom_, processed_, &map_, &frozen_, pf_.averages()};
}

void Slam::resume(const Pose2& pose, const Pose2& odom, int64_t processed, const OccupancyGrid& map,
                  const std::vector<uint8_t>& frozen, const ParticleFilter::Averages& averages) {
  if (started_ || seen_ > 0) throw std::invalid_argument("SLAM resumes only before its first scan");
  if (map.width != map_.width || map.height != map_.height ||
      std::abs(map.resolution - map_.resolution) > 1e-9 ||
      std::abs(map.origin_x - map_.origin_x) > 1e-6 ||
      std::abs(map.origin_y - map_.origin_y) > 1e-6)
    throw std::invalid_argument(fmt::format(
        "the saved map ({}x{} cells of {} m at ({}, {})) is not this SLAM's grid ({}x{} of {} m at "
        "({}, {}))",
        map.width, map.height, map.resolution, map.origin_x, map.origin_y, map_.width, map_.height,
        map_.resolution, map_.origin_x, map_.origin_y));
  if (!frozen.empty() && frozen.size() != map.cells.size())
    throw std::invalid_argument("the saved frozen flags do not fit the map");
  pf_.set_averages(averages);  // validates before anything changes
  if (o_.mode != Mode::kLocalization) map_ = map;  // localization keeps its given map
  frozen_ = frozen;
  build_home_field();
  processed_ = processed;
  pose_ = pose;
  pf_.init_at(pose, 0.01, 0.01, rng_);
  last_odom_ = last_processed_odom_ = odom;
  started_ = true;
}

void Slam::relocalize_at_home(const std::vector<BeamPoint>& beams) {
  if (home_field_.empty() || home_field_.occupied_cells() < 20 ||
      distance(pose_, o_.initial_pose) > o_.home_relocalize_radius)
    return;
  MatcherOptions mo = o_.matcher;
  mo.window_xy = 0.4, mo.window_theta = 0.1;
  mo.prior_xy = 0.2, mo.prior_xy_per_m = 0, mo.prior_theta = 0.1, mo.prior_theta_per_rad = 0;
  mo.min_inlier_fraction = o_.home_relocalize_min_inliers;
  const MatchResult m = match_scan(home_field_, beams, pose_, mo);
  if (!m.ok) return;
  // the correction as a world-frame transform (fix (+) pose_ = m.pose); a small one is left to
  // the filter (home is within a few m of the origin, so its translation is about the pose shift)
  const Pose2 fix = compose(m.pose, inverse(pose_));
  if (std::hypot(fix.x, fix.y) < 0.01 && std::abs(fix.theta) < 0.005) return;
  for (auto& p : pf_.particles()) p.pose = compose(fix, p.pose);
  pose_ = m.pose;
  ++home_fixes_;
}

void Slam::start(const std::vector<BeamPoint>& beams, const Pose2& odom) {
  started_ = true;
  last_odom_ = last_processed_odom_ = odom;
  pose_ = o_.initial_pose;
  if (o_.mode == Mode::kLocalization && o_.global_localization) {
    const auto hyps = global_search(map_, field_, beams, o_.matcher, o_.global_search);
    if (!hyps.empty()) {
      pose_ = hyps.front().pose;
      pf_.init_at(pose_, 0.02, 0.02, rng_);
    } else {  // nothing to search with (no beam hit a wall): random hypotheses, weighed
      pf_.init_global(map_, rng_);
      pf_.weigh(beams, field_, &map_);
      pf_.resample(rng_, &map_);
      pose_ = pf_.estimate();
    }
  } else {
    pf_.init_at(o_.initial_pose, 0.01, 0.01, rng_);
  }
  if (o_.mode == Mode::kFull) map_scan(beams);
  ++processed_;
}

bool Slam::propose_by_matching(const std::vector<BeamPoint>& beams, const Pose2& predicted,
                               const Pose2& step) {
  if (!o_.scan_matching || field_.occupied_cells() <= 20) return false;
  const MatchResult m =
      match_scan(field_, beams, predicted, o_.matcher, std::hypot(step.x, step.y), step.theta);
  last_fit_ = m.inlier_fraction;
  if (!m.ok) return false;
  Eigen::Matrix3d cov = m.covariance * (o_.proposal_inflation * o_.proposal_inflation);
  // keep the proposal within sane bounds (a degenerate corridor makes one axis huge)
  for (int i = 0; i < 2; ++i) cov(i, i) = std::clamp(cov(i, i), 1e-6, 0.05 * 0.05);
  cov(2, 2) = std::clamp(cov(2, 2), 1e-7, 0.05 * 0.05);
  pf_.propose_around(m.pose, cov, rng_);
  return true;
}

SlamUpdate Slam::add_scan(const LaserScan& raw, const std::optional<Pose2>& given) {
  ++seen_;
  SlamUpdate u;
  LaserScan scan = sanitize(raw, static_cast<float>(o_.min_range), &stats_);
  const int64_t t0 = scan.times.empty() ? scan.utime : scan.times.front();
  const int64_t t1 = scan.times.empty() ? scan.utime : scan.times.back();
  u.utime = last_utime_ = t1;
  Pose2 o0, o1;
  const bool have_odom = odom_at(t0, o0) && odom_at(t1, o1);
  if (!have_odom) {  // no odometry: assume the robot stood still
    o0 = o1 = last_odom_;
  }
  const double max_r = o_.mode == Mode::kMapping ? o_.mapper.max_range
                                                 : std::max(o_.mapper.max_range, o_.pf.max_range);
  auto beams = beams_in_reference_frame(scan, {t0, o0}, {t1, o1}, t1, max_r, o_.angle_sign);

  if (o_.mode == Mode::kMapping) {
    // mapping without a pose source: odometry
    pose_ = given ? *given : compose(o_.initial_pose, o1);
    mapper_.update(map_, pose_, beams);
    ++processed_;
    u.pose = pose_;
    u.processed = true;
    last_odom_ = o1;
    return u;
  }
  if (!started_) {
    start(beams, o1);
    if (graph_) graph_->add_node(t1, pose_, beams);
    u.pose = pose_;
    u.processed = true;
    return u;
  }

  // Not enough motion: carry the estimate forward by odometry, do not touch the filter or map.
  const Pose2 since = relative(last_processed_odom_, o1);
  const bool moved = std::hypot(since.x, since.y) >= o_.update_min_xy ||
                     std::abs(since.theta) >= o_.update_min_theta;
  const Pose2 step = relative(last_odom_, o1);
  if (!moved) {
    pose_ = compose(pose_, step);
    for (auto& p : pf_.particles()) p.pose = compose(p.pose, step);
    last_odom_ = o1;
    u.pose = pose_;
    return u;
  }
  const Pose2 predicted = compose(pose_, step);
  if (o_.mode == Mode::kFull || !field_whole_) rebuild_field(predicted);
  last_fit_ = 0;
  const bool matched = propose_by_matching(beams, predicted, step);
  if (!matched) {
    // action model from the particles' own poses
    for (auto& p : pf_.particles()) p.parent = p.pose;
    pf_.predict(last_odom_, o1, rng_);
  }
  pf_.weigh(beams, field_, &map_);
  // Localization: the estimate comes from the weighed particles, before resampling leaves them
  // all equal: particles augmented MCL injects across the map would otherwise enter it (the
  // estimate is the best top_fraction by weight) and pull the pose off.
  const Pose2 weighed = pf_.estimate();
  pf_.resample(rng_, o_.mode == Mode::kLocalization ? &map_ : nullptr);
  pose_ = o_.mode == Mode::kLocalization ? weighed : pf_.estimate();
  if (o_.mode == Mode::kFull) relocalize_at_home(beams);
  const bool turning =
      o_.map_max_turn > 0 && std::abs(angle_diff(o1.theta, o0.theta)) > o_.map_max_turn;
  if (o_.mode == Mode::kFull && !turning) map_scan(beams);
  if (graph_) {
    graph_->add_node(t1, pose_, std::move(beams), o_.mode == Mode::kFull && !turning);
    if (const auto t = graph_->take_correction()) relocate(*t, graph_->render());
  }
  last_odom_ = last_processed_odom_ = o1;
  ++processed_;
  u.pose = pose_;
  u.processed = true;
  u.matched = matched;
  u.spread = pf_.spread();
  u.injected = pf_.injected_last();
  u.fit = last_fit_;
  return u;
}

bool Slam::finish_graph() {
  if (!graph_) return false;
  graph_->finish();
  if (const auto t = graph_->take_correction()) relocate(*t, graph_->render());
  return true;
}

void Slam::relocate(const Pose2& t, OccupancyGrid map) {
  pose_ = compose(t, pose_);
  for (auto& p : pf_.particles()) p.pose = compose(t, p.pose), p.parent = compose(t, p.parent);
  map_ = std::move(map);
  frozen_.clear();
  home_field_ = LikelihoodField();
  since_rebuild_ = 1 << 30;
}

}  // namespace mbot::slam
