// Global localization's first guess (global_search.hpp).
#include "slam/global_search.hpp"

#include <algorithm>
#include <cmath>
#include <queue>
#include <stdexcept>

namespace mbot::slam {

void GlobalSearchOptions::validate() const {
  if (!(step_xy > 0) || !(step_theta > 0) || step_theta > kPi || max_beams < 1 || keep < 1 ||
      !(min_separation_xy >= 0) || !(min_separation_theta >= 0) || !(max_poses >= 1))
    throw std::invalid_argument(
        "global search: steps > 0 (theta <= pi), max_beams and keep >= 1, separations >= 0");
}

namespace {

struct Candidate {
  double score;
  Pose2 pose;
  bool operator>(const Candidate& o) const { return score > o.score; }
};

double mean_score(const LikelihoodField& f, const std::vector<BeamPoint>& hits, const Pose2& p) {
  const double c = std::cos(p.theta), s = std::sin(p.theta);
  double acc = 0;
  for (const auto& b : hits)
    acc += f.score(static_cast<float>(p.x + c * b.x - s * b.y),
                   static_cast<float>(p.y + s * b.x + c * b.y));
  return hits.empty() ? 0 : acc / static_cast<double>(hits.size());
}

/// The best `n` poses of the coarse search (free cells at the step, every heading), unordered.
std::vector<Candidate> coarse_search(const OccupancyGrid& map, const std::vector<BeamPoint>& hits,
                                     const GlobalSearchOptions& o, size_t n) {
  std::vector<int> free;
  for (int i = 0; i < static_cast<int>(map.cells.size()); ++i)
    if (map.cells[i] < 0) free.push_back(i);
  const int headings = std::max(1, static_cast<int>(std::lround(2 * kPi / o.step_theta)));
  int stride = std::max(1, static_cast<int>(std::lround(o.step_xy / map.resolution)));
  while (static_cast<double>(free.size()) / (stride * stride) * headings > o.max_poses) ++stride;
  LikelihoodField coarse;  // blurred to the step: a candidate half a step off still scores
  FieldOptions fo;
  fo.sigma = stride * map.resolution;
  fo.max_dist = 3 * fo.sigma;
  coarse.build(map, fo);
  std::vector<BeamPoint> sub;  // evenly subsampled
  const size_t every = std::max<size_t>(1, hits.size() / static_cast<size_t>(o.max_beams));
  for (size_t i = 0; i < hits.size(); i += every) sub.push_back(hits[i]);
  std::vector<std::pair<float, float>> at;  // the positions tried: free cells at the stride
  for (int idx : free) {
    const int cx = idx % map.width, cy = idx / map.width;
    if (cx % stride == 0 && cy % stride == 0)
      at.emplace_back(static_cast<float>(map.center_x(cx)), static_cast<float>(map.center_y(cy)));
  }
  std::priority_queue<Candidate, std::vector<Candidate>, std::greater<>> best;  // min-heap
  std::vector<float> rx(sub.size()), ry(sub.size());
  for (int k = 0; k < headings; ++k) {
    const double th = wrap_angle(k * 2 * kPi / headings);
    const double c = std::cos(th), s = std::sin(th);
    for (size_t i = 0; i < sub.size(); ++i)
      rx[i] = static_cast<float>(c * sub[i].x - s * sub[i].y),
      ry[i] = static_cast<float>(s * sub[i].x + c * sub[i].y);
    for (const auto& [px, py] : at) {
      float acc = 0;
      for (size_t i = 0; i < sub.size(); ++i) acc += coarse.score(px + rx[i], py + ry[i]);
      const double score = acc / static_cast<double>(sub.size());
      if (best.size() < n) {
        best.push({score, {px, py, th}});
      } else if (score > best.top().score) {
        best.pop();
        best.push({score, {px, py, th}});
      }
    }
  }
  std::vector<Candidate> out;
  while (!best.empty()) out.push_back(best.top()), best.pop();
  return out;
}

}  // namespace

std::vector<GlobalHypothesis> global_search(const OccupancyGrid& map, const LikelihoodField& fine,
                                            const std::vector<BeamPoint>& beams,
                                            const MatcherOptions& matcher,
                                            const GlobalSearchOptions& o) {
  o.validate();
  std::vector<BeamPoint> hits;
  for (const auto& b : beams)
    if (b.hit) hits.push_back(b);
  if (hits.empty() || map.cells.empty() || fine.empty()) return {};
  auto cands = coarse_search(map, hits, o, static_cast<size_t>(o.keep) * 64);
  std::sort(cands.begin(), cands.end(), std::greater<>());
  std::vector<Pose2> distinct;  // non-maximum suppression, best first
  for (const auto& c : cands) {
    if (static_cast<int>(distinct.size()) >= o.keep) break;
    const bool near = std::any_of(distinct.begin(), distinct.end(), [&](const Pose2& d) {
      return distance(d, c.pose) < o.min_separation_xy &&
             std::abs(angle_diff(d.theta, c.pose.theta)) < o.min_separation_theta;
    });
    if (!near) distinct.push_back(c.pose);
  }
  MatcherOptions m = matcher;  // a window of one step around each, no motion prior
  m.window_xy = std::max(m.window_xy, o.step_xy);
  m.window_theta = std::max(m.window_theta, o.step_theta);
  m.prior_xy = m.prior_theta = 1e3;
  m.prior_xy_per_m = m.prior_theta_per_rad = 0;
  m.min_inlier_fraction = 0;
  std::vector<GlobalHypothesis> out;
  for (const auto& guess : distinct) {
    const MatchResult r = match_scan(fine, hits, guess, m);
    const Pose2 p = r.ok ? r.pose : guess;
    out.push_back({p, mean_score(fine, hits, p), r.inlier_fraction});
  }
  std::sort(out.begin(), out.end(), [](const GlobalHypothesis& a, const GlobalHypothesis& b) {
    return a.score > b.score;
  });
  return out;
}

}  // namespace mbot::slam
