#include "slam/graph_backend.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <queue>
#include <stdexcept>

namespace mbot::slam {

void GraphOptions::validate() const {
  if (submap_scans < 2 || closure_every < 1 || !(search_radius > 0) || skip_recent_nodes < 0 ||
      max_submaps_per_try < 1 || !(submap_max_range >= 0) || optimize_every_nodes < 1 ||
      !(min_shift >= 0) || matcher_cache < 1)
    throw std::invalid_argument(
        "graph: submap_scans >= 2, closure_every >= 1, search_radius > 0, skip_recent_nodes >= 0, "
        "max_submaps_per_try >= 1, submap_max_range >= 0, optimize_every_nodes >= 1, min_shift >= "
        "0, "
        "matcher_cache >= 1");
  if (min_chain < 1 || chain_gap_nodes < 1 || !(chain_xy > 0) || !(chain_theta > 0))
    throw std::invalid_argument("graph: min_chain, chain_gap_nodes >= 1; chain_xy, chain_theta > 0");
  if (!(drift_xy > 0) || !(drift_theta > 0) || !(drift_xy_per_m >= 0) || !(drift_theta_per_m >= 0))
    throw std::invalid_argument("graph: drift floors must be > 0, per m >= 0");
  if (!(odom_sigma_xy > 0) || !(odom_sigma_theta > 0) || !(odom_sigma_xy_per_m >= 0) ||
      !(odom_sigma_theta_per_rad >= 0) || !(closure_sigma_xy > 0) || !(closure_sigma_theta > 0))
    throw std::invalid_argument("graph: standard deviations must be > 0 (per m / rad: >= 0)");
  match.validate();
  graph.validate();
}

GraphBackend::GraphBackend(const GraphOptions& o, const OccupancyGrid& grid,
                           const MapperOptions& mapper)
    : o_(o), geometry_(grid), mapper_(mapper), graph_(o.graph), submap_mapper_([&] {
        MapperOptions m = mapper;
        if (o.submap_max_range > 0) m.max_range = std::min(m.max_range, o.submap_max_range);
        return m;
      }()) {
  o_.validate();
  o_.match.through_max_range = submap_mapper_.options().max_range;
  geometry_.cells.clear();
}

void GraphBackend::add_node(int64_t utime, const Pose2& pose, std::vector<BeamPoint> beams,
                            bool mapped) {
  const int n = static_cast<int>(nodes_.size());
  if (n == 0) {
    graph_.add_node(pose);
  } else {
    const Pose2 rel = relative(last_input_, pose);
    graph_.add_node(compose(graph_.pose(n - 1), rel));
    const double d = std::hypot(rel.x, rel.y);
    GraphEdge e;
    e.from = n - 1, e.to = n, e.relative = rel;
    e.sqrt_information =
        sqrt_information(o_.odom_sigma_xy + o_.odom_sigma_xy_per_m * d,
                         o_.odom_sigma_theta + o_.odom_sigma_theta_per_rad * std::abs(rel.theta));
    add_edge(e);
  }
  nodes_.push_back({utime, std::move(beams), mapped});
  last_input_ = pose;
  ++stats_.nodes;
  if (n + 1 - submap_first_ >= o_.submap_scans) {
    finish_submap(submap_first_, n);
    submap_first_ = n + 1;
  }
  if (n % o_.closure_every == 0 && try_closures(n)) new_closures_ = true;
  if (new_closures_ && n - last_optimized_node_ >= o_.optimize_every_nodes) optimize();
  // Drawn into a complete submap and matched: a scan's beams are needed again only to render
  // beam by beam (Intel: 43 MB of them).
  if (o_.render_from_submaps)
    for (; beams_kept_from_ < std::min(submap_first_, n + 1); ++beams_kept_from_)
      std::vector<BeamPoint>().swap(nodes_[size_t(beams_kept_from_)].beams);
}

bool GraphBackend::finish() {
  if (!new_closures_) return false;
  optimize();
  return correction_.has_value();
}

const SubmapMatcher& GraphBackend::matcher(int submap) {
  for (size_t i = 0; i < matchers_.size(); ++i)
    if (matchers_[i].first == submap) {
      std::rotate(matchers_.begin() + static_cast<long>(i),
                  matchers_.begin() + static_cast<long>(i) + 1, matchers_.end());
      return *matchers_.back().second;
    }
  if (static_cast<int>(matchers_.size()) >= o_.matcher_cache) matchers_.erase(matchers_.begin());
  matchers_.emplace_back(submap,
                         std::make_unique<SubmapMatcher>(submaps_[size_t(submap)].grid, o_.match));
  return *matchers_.back().second;
}

void GraphBackend::finish_submap(int first, int last) {
  Submap s;
  s.first = first, s.last = last;
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (int i = first; i <= last; ++i) {
    const Pose2& p = graph_.pose(i);
    x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
    s.cx += p.x, s.cy += p.y;
    s.poses.push_back(p);
  }
  s.cx /= (last - first + 1), s.cy /= (last - first + 1);
  const double res = geometry_.resolution, r = submap_mapper_.options().max_range + 2 * res;
  const int w = static_cast<int>(std::ceil((x1 - x0 + 2 * r) / res));
  const int h = static_cast<int>(std::ceil((y1 - y0 + 2 * r) / res));
  s.grid = OccupancyGrid(w, h, res, x0 - r, y0 - r, 0);
  for (int i = first; i <= last; ++i)
    if (nodes_[size_t(i)].mapped)
      submap_mapper_.update(s.grid, graph_.pose(i), nodes_[size_t(i)].beams);
  submaps_.push_back(std::move(s));
  ++stats_.submaps;
}

void GraphBackend::add_edge(const GraphEdge& e) {
  graph_.add_edge(e);
  link(e);
}

void GraphBackend::link(const GraphEdge& e) {
  adjacent_.resize(size_t(graph_.nodes()));
  const double len = std::hypot(e.relative.x, e.relative.y);
  adjacent_[size_t(e.from)].push_back({e.to, len});
  adjacent_[size_t(e.to)].push_back({e.from, len});
}

std::vector<double> GraphBackend::graph_distances(int n, double limit) const {
  std::vector<double> d(size_t(graph_.nodes()), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  d[size_t(n)] = 0;
  open.push({0.0, n});
  while (!open.empty()) {
    const auto [dn, u] = open.top();
    open.pop();
    if (dn > d[size_t(u)] || dn > limit) continue;
    if (size_t(u) >= adjacent_.size()) continue;
    for (const auto& [v, len] : adjacent_[size_t(u)])
      if (dn + len < d[size_t(v)]) d[size_t(v)] = dn + len, open.push({dn + len, v});
  }
  return d;
}

bool GraphBackend::try_closures(int n) {
  const Pose2 here = graph_.pose(n);
  std::vector<std::pair<double, int>> near;
  for (int i = 0; i < static_cast<int>(submaps_.size()); ++i) {
    const Submap& s = submaps_[size_t(i)];
    if (s.last >= n - o_.skip_recent_nodes) continue;
    // the submap's centre moved with its first node since it was rendered
    const Pose2 c = compose(graph_.pose(s.first), relative(s.poses.front(), {s.cx, s.cy, 0}));
    const double d = std::hypot(c.x - here.x, c.y - here.y);
    if (d <= o_.search_radius) near.push_back({d, i});
  }
  std::sort(near.begin(), near.end());
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double limit = o_.drift_xy_per_m > 0
                           ? std::max(0.0, (o_.match.window_xy - o_.drift_xy) / o_.drift_xy_per_m)
                           : 0.0;
  const std::vector<double> dist = graph_distances(n, limit);
  if (static_cast<int>(near.size()) > o_.max_submaps_per_try)
    near.resize(size_t(o_.max_submaps_per_try));
  bool added = false;
  for (const auto& [d, i] : near) {
    const Submap& s = submaps_[size_t(i)];
    const Pose2 guess = compose(s.poses.front(), relative(graph_.pose(s.first), here));
    ++stats_.closures_tried;
    double driven = kInf;
    for (int k = s.first; k <= s.last; ++k) driven = std::min(driven, dist[size_t(k)]);
    const double window = o_.drift_xy + o_.drift_xy_per_m * driven;
    const SubmapMatch m = matcher(i).match(nodes_[size_t(n)].beams, guess, window,
                                           o_.drift_theta + o_.drift_theta_per_m * driven);
    if (m.ambiguous) ++stats_.closures_ambiguous;
    if (m.crossed_walls) ++stats_.closures_through_walls;
    if (m.ambiguous || m.crossed_walls) break_chain(i);
    if (!m.ok) continue;
    // from the submap's node nearest to the matched pose: the part of the submap the scan fits
    // was drawn mostly from there, and the front end's drift inside the submap since its first
    // node does not enter the edge
    int k = 0;
    for (int j = 1; j < static_cast<int>(s.poses.size()); ++j)
      if (distance(s.poses[size_t(j)], m.pose) < distance(s.poses[size_t(k)], m.pose)) k = j;
    GraphEdge e;
    e.from = s.first + k, e.to = n, e.relative = relative(s.poses[size_t(k)], m.pose);
    e.robust = true;
    e.sqrt_information = sqrt_information(o_.closure_sigma_xy, o_.closure_sigma_theta);
    if (window < o_.match.window_xy) {  // a place the graph already holds this close: at once
      add_edge(e);
      ++stats_.closures_accepted;
      added = true;
    } else if (extend_chain(i, n, e)) {
      added = true;
    }
  }
  return added;
}

void GraphBackend::break_chain(int submap) {
  const auto it = chains_.find(submap);
  if (it == chains_.end()) return;
  stats_.closures_unconfirmed += static_cast<int64_t>(it->second.pending.size());
  chains_.erase(it);
}

bool GraphBackend::extend_chain(int i, int n, const GraphEdge& e) {
  const Pose2 matched = compose(graph_.pose(e.from), e.relative);  // where the match puts node n
  const Pose2 correction = compose(matched, inverse(graph_.pose(n)));
  auto it = chains_.find(i);
  if (it != chains_.end()) {
    const Chain& c = it->second;
    const Pose2 predicted = compose(c.correction, graph_.pose(n));
    if (n - c.last_node > o_.chain_gap_nodes || distance(predicted, matched) > o_.chain_xy ||
        std::abs(angle_diff(predicted.theta, matched.theta)) > o_.chain_theta)
      break_chain(i), it = chains_.end();
  }
  if (it == chains_.end()) it = chains_.emplace(i, Chain{}).first;
  Chain& c = it->second;
  c.last_node = n, c.correction = correction, ++c.length;
  c.pending.push_back(e);
  if (c.length < o_.min_chain) return false;
  for (const auto& p : c.pending) add_edge(p);
  stats_.closures_accepted += static_cast<int64_t>(c.pending.size());
  c.pending.clear();
  return true;
}

void GraphBackend::optimize() {
  new_closures_ = false;
  const int n = graph_.nodes() - 1;
  last_optimized_node_ = n;
  std::vector<Pose2> before(size_t(n) + 1);
  for (int i = 0; i <= n; ++i) before[size_t(i)] = graph_.pose(i);
  const OptimizeSummary s = graph_.optimize();
  ++stats_.optimizations;
  stats_.closures_rejected += s.rejected;
  if (s.rejected > 0) {  // the adjacency follows the edges the graph kept
    adjacent_.assign(size_t(graph_.nodes()), {});
    for (const auto& e : graph_.edges()) link(e);
  }
  double shift = 0;
  for (int i = 0; i <= n; ++i)
    shift = std::max({shift, distance(before[size_t(i)], graph_.pose(i)),
                      std::abs(angle_diff(before[size_t(i)].theta, graph_.pose(i).theta))});
  if (shift < o_.min_shift) return;
  // the front end's frame -> the optimized one, at the newest node
  const Pose2 t = compose(graph_.pose(n), inverse(last_input_));
  last_input_ = graph_.pose(n);
  correction_ = correction_ ? compose(t, *correction_) : t;
  ++stats_.corrections;
}

std::optional<Pose2> GraphBackend::take_correction() {
  auto c = correction_;
  correction_.reset();
  return c;
}

OccupancyGrid GraphBackend::render() const {
  OccupancyGrid g(geometry_.width, geometry_.height, geometry_.resolution, geometry_.origin_x,
                  geometry_.origin_y, 0);
  size_t from = 0;
  if (o_.render_from_submaps && !submaps_.empty()) {
    for (const auto& s : submaps_) draw_submap(g, s);
    from = static_cast<size_t>(submaps_.back().last) + 1;
  }
  for (size_t i = from; i < nodes_.size(); ++i)
    if (nodes_[i].mapped) mapper_.update(g, graph_.pose(static_cast<int>(i)), nodes_[i].beams);
  return g;
}

void GraphBackend::draw_submap(OccupancyGrid& g, const Submap& s) const {
  // t takes where the submap was drawn onto where its first node is now, the frame the matcher
  // puts scans into it by (its nodes' relative poses inside it stay as drawn; anchored at the
  // middle node instead, Intel's error rose from 0.0220 to 0.0253 m); each map cell in the moved
  // submap's bounds takes the log-odds of the submap cell under its centre.
  const Pose2 t = compose(graph_.pose(s.first), inverse(s.poses.front()));
  const Pose2 back = inverse(t);
  const OccupancyGrid& m = s.grid;
  const double res = g.resolution;
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (int k = 0; k < 4; ++k) {
    const double mx = m.origin_x + ((k & 1) ? m.width * m.resolution : 0.0);
    const double my = m.origin_y + ((k & 2) ? m.height * m.resolution : 0.0);
    const Pose2 c = compose(t, Pose2{mx, my, 0.0});
    x0 = std::min(x0, c.x), y0 = std::min(y0, c.y), x1 = std::max(x1, c.x), y1 = std::max(y1, c.y);
  }
  const int gx0 = std::max(0, static_cast<int>(std::floor((x0 - g.origin_x) / res)));
  const int gy0 = std::max(0, static_cast<int>(std::floor((y0 - g.origin_y) / res)));
  const int gx1 = std::min(g.width - 1, static_cast<int>(std::floor((x1 - g.origin_x) / res)));
  const int gy1 = std::min(g.height - 1, static_cast<int>(std::floor((y1 - g.origin_y) / res)));
  const double c = std::cos(back.theta), sn = std::sin(back.theta), inv = 1.0 / m.resolution;
  for (int gy = gy0; gy <= gy1; ++gy) {
    const double wy = g.origin_y + (gy + 0.5) * res;
    for (int gx = gx0; gx <= gx1; ++gx) {
      const double wx = g.origin_x + (gx + 0.5) * res;
      const double px = back.x + c * wx - sn * wy, py = back.y + sn * wx + c * wy;
      const int sx = static_cast<int>(std::floor((px - m.origin_x) * inv));
      const int sy = static_cast<int>(std::floor((py - m.origin_y) * inv));
      if (sx < 0 || sy < 0 || sx >= m.width || sy >= m.height) continue;
      const int v = m.at(sx, sy);
      if (v == 0) continue;
      int8_t& cell = g.at(gx, gy);
      cell = static_cast<int8_t>(std::clamp(cell + v, -127, 127));
    }
  }
}

std::vector<TimedPose> GraphBackend::trajectory() const {
  std::vector<TimedPose> out;
  out.reserve(nodes_.size());
  for (size_t i = 0; i < nodes_.size(); ++i)
    out.push_back({nodes_[i].utime, graph_.pose(static_cast<int>(i))});
  return out;
}

}  // namespace mbot::slam
