#include "slam/submap_matcher.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "slam/mapping.hpp"
#include "slam/scan_matcher.hpp"

namespace mbot::slam {

void SubmapMatchOptions::validate() const {
  if (!(window_xy > 0) || !(window_theta >= 0) || depth < 0 || depth > 10 ||
      !(min_score > 0 && min_score <= 1) || !(ambiguity_ratio > 0 && ambiguity_ratio <= 1) ||
      !(exclusion_xy >= 0) || !(exclusion_theta >= 0) || min_points < 1 ||
      !(unknown_score >= 0 && unknown_score <= 1) ||
      !(max_through_walls >= 0 && max_through_walls <= 1) || wall_log_odds < 1 ||
      wall_log_odds > 127 || !(through_margin >= 0) || !(through_max_range >= 0))
    throw std::invalid_argument(
        "submap matcher: window_xy > 0, window_theta >= 0, 0 <= depth <= 10, min_score and "
        "ambiguity_ratio in (0, 1], exclusions >= 0, min_points >= 1, unknown_score and "
        "max_through_walls in [0, 1], 1 <= wall_log_odds <= 127, through_margin and "
        "through_max_range >= 0");
  field.validate();
}

SubmapMatcher::SubmapMatcher(const OccupancyGrid& submap, const SubmapMatchOptions& o) : o_(o) {
  o_.validate();
  field_.build(submap, o_.field);
  w_ = submap.width, h_ = submap.height, res_ = submap.resolution;
  ox_ = submap.origin_x, oy_ = submap.origin_y;
  pad_ = (1 << o_.depth) - 1;
  const int W = w_ + pad_, H = h_ + pad_;
  levels_.assign(static_cast<size_t>(o_.depth) + 1, std::vector<uint8_t>(size_t(W) * H, 0));
  free_.assign(size_t(w_) * h_, 0);
  wall_.assign(size_t(w_) * h_, 0);
  for (int y = 0; y < h_; ++y)
    for (int x = 0; x < w_; ++x) {
      const float s = field_.score(static_cast<float>(ox_ + (x + 0.5) * res_),
                                   static_cast<float>(oy_ + (y + 0.5) * res_));
      const int8_t c = submap.at(x, y);
      double v = std::exp(s);
      if (c == 0) v = std::max(v, o_.unknown_score);
      free_[size_t(y) * w_ + x] = c < 0;
      wall_[size_t(y) * w_ + x] = c >= o_.wall_log_odds;
      levels_[0][size_t(y + pad_) * W + (x + pad_)] = static_cast<uint8_t>(std::lround(255.0 * v));
    }
  for (int k = 1; k <= o_.depth; ++k) {
    const int s = 1 << (k - 1);
    const auto& lo = levels_[size_t(k) - 1];
    auto& hi = levels_[size_t(k)];
    auto at = [&](int X, int Y) -> uint8_t {  // padded coordinates
      return X < W && Y < H ? lo[size_t(Y) * W + X] : 0;
    };
    for (int Y = 0; Y < H; ++Y)
      for (int X = 0; X < W; ++X)
        hi[size_t(Y) * W + X] = std::max({at(X, Y), at(X + s, Y), at(X, Y + s), at(X + s, Y + s)});
  }
}

float SubmapMatcher::score(const Rotated& r, int level, int dx, int dy) const {
  const int W = w_ + pad_, H = h_ + pad_;
  const auto& g = levels_[size_t(level)];
  uint32_t sum = 0;
  for (size_t i = 0; i < r.cx.size(); ++i) {
    const int X = r.cx[i] + dx + pad_, Y = r.cy[i] + dy + pad_;
    if (static_cast<unsigned>(X) < static_cast<unsigned>(W) &&
        static_cast<unsigned>(Y) < static_cast<unsigned>(H))
      sum += g[size_t(Y) * W + X];
  }
  return static_cast<float>(sum) / (255.0f * static_cast<float>(r.cx.size()));
}

SubmapMatcher::Candidate SubmapMatcher::search(const std::vector<Rotated>& rot, int wx, float floor,
                                               const Candidate* excl, int excl_cells,
                                               int excl_angles) const {
  Candidate best;
  best.score = floor;
  best.a = -1;
  // whole range [dx, dx + 2^k) x [dy, dy + 2^k) at angle a inside the exclusion zone
  auto excluded = [&](const Candidate& c, int k) {
    if (!excl) return false;
    const int n = (1 << k) - 1;
    return std::abs(c.a - excl->a) <= excl_angles && c.dx >= excl->dx - excl_cells &&
           c.dx + n <= excl->dx + excl_cells && c.dy >= excl->dy - excl_cells &&
           c.dy + n <= excl->dy + excl_cells;
  };
  auto by_score = [](const Candidate& a, const Candidate& b) { return a.score > b.score; };
  // depth-first, best child first; a branch whose bound cannot beat the best is cut
  auto descend = [&](auto&& self, std::vector<Candidate>& cands, int k) -> void {
    std::sort(cands.begin(), cands.end(), by_score);
    for (const auto& c : cands) {
      if (c.score <= best.score) break;
      if (excluded(c, k)) continue;
      if (k == 0) {
        best = c;
        continue;
      }
      const int s = 1 << (k - 1);
      std::vector<Candidate> kids;
      for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i) {
          Candidate n{c.a, c.dx + i * s, c.dy + j * s, 0};
          if (n.dx > wx || n.dy > wx) continue;
          n.score = score(rot[size_t(c.a)], k - 1, n.dx, n.dy);
          kids.push_back(n);
        }
      self(self, kids, k - 1);
    }
  };
  std::vector<Candidate> top;
  const int step = 1 << o_.depth;
  for (int a = 0; a < static_cast<int>(rot.size()); ++a)
    for (int dy = -wx; dy <= wx; dy += step)
      for (int dx = -wx; dx <= wx; dx += step)
        top.push_back({a, dx, dy, score(rot[size_t(a)], o_.depth, dx, dy)});
  descend(descend, top, o_.depth);
  return best;
}

SubmapMatch SubmapMatcher::match(const std::vector<BeamPoint>& points, const Pose2& guess,
                                 double window_xy, double window_theta) const {
  if (!(window_xy > 0)) window_xy = o_.window_xy;
  if (!(window_theta > 0)) window_theta = o_.window_theta;
  window_xy = std::min(window_xy, o_.window_xy),
  window_theta = std::min(window_theta, o_.window_theta);
  SubmapMatch out;
  std::vector<BeamPoint> hits;
  double max_r = 1.0;
  for (const auto& p : points)
    if (p.hit) {
      hits.push_back(p);
      max_r = std::max(max_r, std::hypot(double(p.x), double(p.y)));
    }
  if (static_cast<int>(hits.size()) < o_.min_points || field_.occupied_cells() == 0) return out;
  // angular step: the farthest point moves by at most one cell (Hess et al. eq. 7)
  const double dtheta = std::acos(1.0 - res_ * res_ / (2.0 * max_r * max_r));
  const int na = static_cast<int>(std::ceil(window_theta / dtheta));
  const int wx = static_cast<int>(std::ceil(window_xy / res_));
  std::vector<Rotated> rot(size_t(2 * na + 1));
  for (int a = -na; a <= na; ++a) {
    Rotated& r = rot[size_t(a + na)];
    r.theta = guess.theta + a * dtheta;
    const double c = std::cos(r.theta), s = std::sin(r.theta);
    for (const auto& p : hits) {
      const double x = guess.x + c * p.x - s * p.y, y = guess.y + s * p.x + c * p.y;
      r.cx.push_back(static_cast<int>(std::floor((x - ox_) / res_)));
      r.cy.push_back(static_cast<int>(std::floor((y - oy_) / res_)));
    }
  }
  const Candidate best = search(rot, wx, static_cast<float>(o_.min_score), nullptr, 0, 0);
  if (best.a < 0) return out;
  out.score = best.score;
  // the best on the window's edge is no peak: the true pose may lie outside the window
  if (std::abs(best.dx) >= wx || std::abs(best.dy) >= wx || (na > 0 && std::abs(best.a - na) >= na))
    return out;
  const int excl_cells = static_cast<int>(std::ceil(o_.exclusion_xy / res_));
  const int excl_angles = static_cast<int>(std::ceil(o_.exclusion_theta / dtheta));
  const Candidate second = search(rot, wx, static_cast<float>(o_.ambiguity_ratio * best.score),
                                  &best, excl_cells, excl_angles);
  if (second.a >= 0) {
    out.second_score = second.score;
    out.ambiguous = true;
    return out;
  }
  const Pose2 coarse{guess.x + best.dx * res_, guess.y + best.dy * res_, rot[size_t(best.a)].theta};
  MatcherOptions r;
  r.window_xy = res_, r.step_xy = res_ / 2, r.window_theta = dtheta, r.step_theta = dtheta / 2;
  r.prior_xy = 1.0, r.prior_theta = 1.0, r.prior_xy_per_m = 0, r.prior_theta_per_rad = 0;
  r.min_inlier_fraction = 0.0;
  r.max_points = static_cast<int>(hits.size());
  const MatchResult fine = match_scan(field_, hits, coarse, r);
  const bool near = std::hypot(fine.pose.x - coarse.x, fine.pose.y - coarse.y) <= 2 * res_ &&
                    std::abs(angle_diff(fine.pose.theta, coarse.theta)) <= 2 * dtheta;
  out.pose = near ? fine.pose : coarse;
  if (o_.require_free_at_pose) {
    const int cx = static_cast<int>(std::floor((out.pose.x - ox_) / res_));
    const int cy = static_cast<int>(std::floor((out.pose.y - oy_) / res_));
    if (cx < 0 || cy < 0 || cx >= w_ || cy >= h_ || !free_[size_t(cy) * w_ + cx]) return out;
  }
  out.through_walls = through_walls(points, out.pose);
  out.crossed_walls = out.through_walls > o_.max_through_walls;
  if (out.crossed_walls) return out;
  out.ok = true;
  return out;
}

double SubmapMatcher::through_walls(const std::vector<BeamPoint>& points, const Pose2& pose) const {
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  auto cell = [&](double x, double y, int& cx, int& cy) {
    cx = static_cast<int>(std::floor((pose.x + c * x - s * y - ox_) / res_));
    cy = static_cast<int>(std::floor((pose.y + s * x + c * y - oy_) / res_));
  };
  std::vector<std::pair<int, int>> ray;
  int n = 0, through = 0;
  for (const auto& p : points) {
    const double dx = p.x - p.ox, dy = p.y - p.oy, len = std::hypot(dx, dy);
    if (len <= o_.through_margin) continue;
    double k = (len - o_.through_margin) / len;  // the last `through_margin` is not checked
    if (o_.through_max_range > 0) k = std::min(k, o_.through_max_range / len);
    int x0, y0, x1, y1;
    cell(p.ox, p.oy, x0, y0);
    cell(p.ox + k * dx, p.oy + k * dy, x1, y1);
    bresenham(x0, y0, x1, y1, ray);
    ++n;
    // a beam that crossed a wall and ends away from every wall of the submap: it went where the
    // submap says it could not. A beam grazing the wall it runs along (the cells of the wall's
    // noisy line beside it) ends on a wall, and is not counted.
    const double ex = pose.x + c * p.x - s * p.y, ey = pose.y + s * p.x + c * p.y;
    if (std::exp(field_.score(static_cast<float>(ex), static_cast<float>(ey))) >= 0.5) continue;
    for (const auto& [x, y] : ray)
      if (x >= 0 && y >= 0 && x < w_ && y < h_ && wall_[size_t(y) * w_ + x]) {
        ++through;
        break;
      }
  }
  return n ? static_cast<double>(through) / n : 0.0;
}

}  // namespace mbot::slam
