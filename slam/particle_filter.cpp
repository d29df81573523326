// Particle filter localization.
#include "slam/particle_filter.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace mbot::slam {

void PfOptions::validate() const {
  if (particles < 1 || particles > 1'000'000)
    throw std::invalid_argument("particle count must be in [1, 1e6]");
  if (k1 < 0 || k2 < 0 || min_trans_std < 0 || min_rot_std < 0)
    throw std::invalid_argument("motion noise must be >= 0");
  if (!(resample_ess > 0 && resample_ess <= 1))
    throw std::invalid_argument("resample_ess must be in (0, 1]");
  if (!(top_fraction > 0 && top_fraction <= 1))
    throw std::invalid_argument("top_fraction must be in (0, 1]");
  if (!(beam_correlation >= 1)) throw std::invalid_argument("beam_correlation must be >= 1");
  if (beam_stride < 1) throw std::invalid_argument("beam_stride must be >= 1");
}

ParticleFilter::ParticleFilter(const PfOptions& o) : o_(o) { o_.validate(); }

double mean_angle(const std::vector<double>& a, const std::vector<double>& w) {
  double s = 0, c = 0;
  for (size_t i = 0; i < a.size(); ++i) s += w[i] * std::sin(a[i]), c += w[i] * std::cos(a[i]);
  return std::atan2(s, c);
}

void ParticleFilter::init_at(const Pose2& p, double sxy, double sth, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0, 1);
  p_.assign(o_.particles, {});
  for (auto& q : p_) {
    q.pose = {p.x + sxy * n(rng), p.y + sxy * n(rng), wrap_angle(p.theta + sth * n(rng))};
    q.parent = q.pose;
    q.weight = 1.0 / o_.particles;
    q.injected = false;
  }
}

void ParticleFilter::init_global(const OccupancyGrid& map, std::mt19937_64& rng) {
  free_cells_.clear();
  for (int i = 0; i < static_cast<int>(map.cells.size()); ++i)
    if (map.cells[i] < 0) free_cells_.push_back(i);
  free_src_ = &map;
  if (free_cells_.empty())
    throw std::invalid_argument("global localization: the map has no free cells");
  std::uniform_int_distribution<size_t> pick(0, free_cells_.size() - 1);
  std::uniform_real_distribution<double> u(0, 1);
  const int n = std::max(o_.particles, o_.global_particles);
  p_.assign(n, {});
  for (auto& q : p_) {
    const int c = free_cells_[pick(rng)];
    q.pose = {map.center_x(c % map.width) + (u(rng) - 0.5) * map.resolution,
              map.center_y(c / map.width) + (u(rng) - 0.5) * map.resolution,
              wrap_angle(u(rng) * 2 * kPi)};
    q.parent = q.pose;
    q.weight = 1.0 / n;
    q.injected = false;
  }
}

void ParticleFilter::predict(const Pose2& from, const Pose2& to, std::mt19937_64& rng) {
  const double dx = to.x - from.x, dy = to.y - from.y;
  const double trans = std::hypot(dx, dy);
  double rot1 = trans < 1e-4 ? 0.0 : angle_diff(std::atan2(dy, dx), from.theta);
  // driving backwards: a rotation of ~pi then forward would be wrong; flip to a negative
  // translation
  double t = trans;
  if (std::abs(rot1) > kPi / 2) {
    rot1 = wrap_angle(rot1 + kPi);
    t = -trans;
  }
  const double rot2 = angle_diff(angle_diff(to.theta, from.theta), rot1);
  const double s1 = std::max(o_.min_rot_std, o_.k1 * std::abs(rot1));
  const double s2 = std::max(o_.min_trans_std, o_.k2 * trans);
  const double s3 = std::max(o_.min_rot_std, o_.k1 * std::abs(rot2));
  std::normal_distribution<double> n(0, 1);
  for (auto& q : p_) {
    q.parent = q.pose;
    const double r1 = rot1 + s1 * n(rng), tt = t + s2 * n(rng), r2 = rot2 + s3 * n(rng);
    const double h = q.pose.theta + r1;
    q.pose = {q.pose.x + tt * std::cos(h), q.pose.y + tt * std::sin(h), wrap_angle(h + r2)};
  }
}

void ParticleFilter::propose_around(const Pose2& center, const Eigen::Matrix3d& cov,
                                    std::mt19937_64& rng) {
  Eigen::LLT<Eigen::Matrix3d> llt(cov);
  const Eigen::Matrix3d L = llt.info() == Eigen::Success
                                ? Eigen::Matrix3d(llt.matrixL())
                                : Eigen::Matrix3d(Eigen::Vector3d(0.01, 0.01, 0.01).asDiagonal());
  std::normal_distribution<double> n(0, 1);
  for (auto& q : p_) {
    q.parent = q.pose;
    const Eigen::Vector3d e = L * Eigen::Vector3d(n(rng), n(rng), n(rng));
    q.pose = {center.x + e.x(), center.y + e.y(), wrap_angle(center.theta + e.z())};
    q.injected = false;
  }
}

double ParticleFilter::weigh(const std::vector<BeamPoint>& beams, const LikelihoodField& field,
                             const OccupancyGrid* grid) {
  bx_.clear();
  by_.clear();
  for (size_t i = 0; i < beams.size(); i += o_.beam_stride) {
    const auto& b = beams[i];
    if (!b.hit) continue;
    if (std::hypot(b.x - b.ox, b.y - b.oy) >= o_.max_range) continue;
    bx_.push_back(b.x);
    by_.push_back(b.y);
  }
  const size_t m = bx_.size();
  logw_.resize(p_.size());
  const float* X = bx_.data();
  const float* Y = by_.data();
  double sum_lik = 0;
  for (size_t k = 0; k < p_.size(); ++k) {
    const auto& q = p_[k].pose;
    const float c = static_cast<float>(std::cos(q.theta)),
                s = static_cast<float>(std::sin(q.theta));
    const float px = static_cast<float>(q.x), py = static_cast<float>(q.y);
    double ll = 0;
    if (o_.sensor == SensorModel::kLikelihoodField) {
      float acc = 0;
      for (size_t i = 0; i < m; ++i)
        acc += field.score(px + c * X[i] - s * Y[i], py + s * X[i] + c * Y[i]);
      ll = acc / o_.beam_correlation;
      sum_lik += std::exp(acc / std::max<size_t>(1, m));
    } else {
      double acc = 0;
      for (size_t i = 0; i < m; ++i) {
        const float wx = px + c * X[i] - s * Y[i], wy = py + s * X[i] + c * Y[i];
        const int cx = grid->cell_x(wx), cy = grid->cell_y(wy);
        if (!grid->in_bounds(cx, cy)) continue;
        const int8_t v = grid->at(cx, cy);
        acc += v > 0 ? 0.5 : (v < 0 ? 0.1 : 0.0);
      }
      ll = std::log(std::max(1e-12, acc));  // the report's weight is the sum of scores
      sum_lik += acc / std::max<size_t>(1, m);
    }
    logw_[k] = ll + std::log(std::max(1e-300, p_[k].weight));
  }
  const double mx = *std::max_element(logw_.begin(), logw_.end());
  double tot = 0;
  for (size_t k = 0; k < p_.size(); ++k) tot += (p_[k].weight = std::exp(logw_[k] - mx));
  for (auto& q : p_) q.weight /= tot;
  const double avg = sum_lik / std::max<size_t>(1, p_.size());
  if (o_.augmented) {
    if (w_slow_ == 0) w_slow_ = w_fast_ = avg;
    w_slow_ += o_.alpha_slow * (avg - w_slow_);
    w_fast_ += o_.alpha_fast * (avg - w_fast_);
  }
  return avg;
}

void ParticleFilter::set_averages(const Averages& a) {
  if (!(std::isfinite(a.slow) && std::isfinite(a.fast) && a.slow >= 0 && a.fast >= 0))
    throw std::invalid_argument("augmented MCL's averages must be finite and >= 0");
  w_slow_ = a.slow, w_fast_ = a.fast;
}

double ParticleFilter::ess() const {
  double s2 = 0;
  for (const auto& q : p_) s2 += q.weight * q.weight;
  return s2 > 0 ? 1.0 / s2 : 0.0;
}

bool ParticleFilter::resample(std::mt19937_64& rng, const OccupancyGrid* map) {
  injected_ = 0;
  double inject_p = 0;
  if (o_.augmented && map && w_slow_ > 0) inject_p = std::max(0.0, 1.0 - w_fast_ / w_slow_);
  if (ess() >= o_.resample_ess * p_.size() && inject_p <= 0.05) return false;
  // low-variance (systematic) resampling
  // draws `particles` (after a global start with more hypotheses, the set shrinks to it)
  const size_t n_out = std::min(p_.size(), static_cast<size_t>(o_.particles));
  std::vector<Particle> out;
  out.reserve(n_out);
  const double n = static_cast<double>(n_out);
  std::uniform_real_distribution<double> u(0, 1.0 / n);
  const double r = u(rng);
  double c = p_[0].weight;
  size_t i = 0;
  for (size_t m = 0; m < n_out; ++m) {
    const double target = r + m / n;
    while (target > c && i + 1 < p_.size()) c += p_[++i].weight;
    out.push_back(p_[i]);
    out.back().weight = 1.0 / n;
    out.back().injected = false;
  }
  if (inject_p > 0.05 && map) {
    if (free_src_ != map) {
      free_cells_.clear();
      for (int k = 0; k < static_cast<int>(map->cells.size()); ++k)
        if (map->cells[k] < 0) free_cells_.push_back(k);
      free_src_ = map;
    }
    if (!free_cells_.empty()) {
      std::uniform_real_distribution<double> uu(0, 1);
      std::uniform_int_distribution<size_t> pick(0, free_cells_.size() - 1);
      for (auto& q : out) {
        if (uu(rng) >= inject_p) continue;
        const int cidx = free_cells_[pick(rng)];
        q.pose = {map->center_x(cidx % map->width), map->center_y(cidx / map->width),
                  wrap_angle(uu(rng) * 2 * kPi)};
        q.parent = q.pose;
        q.injected = true;
        ++injected_;
      }
    }
  }
  p_ = std::move(out);
  return true;
}

Pose2 ParticleFilter::estimate() const {
  if (p_.empty()) return {};
  std::vector<size_t> idx(p_.size());
  std::iota(idx.begin(), idx.end(), 0);
  const size_t k = std::max<size_t>(1, static_cast<size_t>(std::ceil(o_.top_fraction * p_.size())));
  std::partial_sort(idx.begin(), idx.begin() + k, idx.end(),
                    [&](size_t a, size_t b) { return p_[a].weight > p_[b].weight; });
  double sx = 0, sy = 0, sw = 0;
  std::vector<double> th, w;
  for (size_t j = 0; j < k; ++j) {
    const auto& q = p_[idx[j]];
    const double wt = q.weight > 0 ? q.weight : 1e-300;
    sx += wt * q.pose.x, sy += wt * q.pose.y, sw += wt;
    th.push_back(q.pose.theta);
    w.push_back(wt);
  }
  return {sx / sw, sy / sw, mean_angle(th, w)};
}

double ParticleFilter::spread() const {
  const Pose2 e = estimate();
  double s = 0;
  for (const auto& q : p_)
    s += (q.pose.x - e.x) * (q.pose.x - e.x) + (q.pose.y - e.y) * (q.pose.y - e.y);
  return p_.empty() ? 0 : std::sqrt(s / p_.size());
}

double ParticleFilter::core_spread(const Pose2& e, double fraction) const {
  if (p_.empty()) return 0;
  std::vector<double> d;
  d.reserve(p_.size());
  for (const auto& q : p_)
    if (!q.injected) d.push_back(std::hypot(q.pose.x - e.x, q.pose.y - e.y));
  if (d.empty())
    for (const auto& q : p_) d.push_back(std::hypot(q.pose.x - e.x, q.pose.y - e.y));
  const size_t k = std::min(d.size() - 1, static_cast<size_t>(fraction * d.size()));
  std::nth_element(d.begin(), d.begin() + k, d.end());
  return d[k];
}

}  // namespace mbot::slam
