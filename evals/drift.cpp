// Odometry drift statistics (see drift.hpp).
#include "evals/drift.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mbot::evals {

DriftStats drift_stats(const std::vector<Pose2>& truth, const std::vector<Pose2>& odo,
                       double window_m) {
  if (truth.size() != odo.size())
    throw std::invalid_argument("drift_stats: truth and odometry differ in length");
  DriftStats d;
  const size_t n = truth.size();
  if (n == 0) return d;
  std::vector<double> s(n, 0.0);  // true path length at each sample
  for (size_t i = 1; i < n; ++i) s[i] = s[i - 1] + distance(truth[i - 1], truth[i]);
  d.path_m = s.back();
  double sp = 0, sh = 0;
  for (size_t i = 0; i < n; ++i) {
    sp += distance(truth[i], odo[i]);
    sh += std::abs(angle_diff(truth[i].theta, odo[i].theta));
  }
  d.final_pos_err_m = distance(truth.back(), odo.back());
  d.final_heading_err_deg = std::abs(angle_diff(truth.back().theta, odo.back().theta)) * 180 / kPi;
  // distance to the true path: every 10th odometry sample against every segment
  int np = 0;
  for (size_t i = 0; i < n; i += 10) {
    double best = distance(truth[0], odo[i]);
    for (size_t k = 1; k < n; ++k) {
      const double ax = truth[k - 1].x, ay = truth[k - 1].y, bx = truth[k].x - ax,
                   by = truth[k].y - ay, px = odo[i].x - ax, py = odo[i].y - ay;
      const double l2 = bx * bx + by * by;
      const double u = l2 > 0 ? std::clamp((px * bx + py * by) / l2, 0.0, 1.0) : 0.0;
      best = std::min(best, std::hypot(px - u * bx, py - u * by));
    }
    d.mean_path_dev_m += best;
    d.max_path_dev_m = std::max(d.max_path_dev_m, best);
    ++np;
  }
  d.mean_path_dev_m /= np;
  d.mean_pos_err_m = sp / static_cast<double>(n);
  d.mean_heading_err_deg = sh / static_cast<double>(n) * 180.0 / kPi;
  double wt = 0, wh = 0;
  size_t j = 0;
  for (size_t i = 0; i < n; ++i) {
    while (j < n && s[j] - s[i] < window_m) ++j;
    if (j >= n) break;
    const Pose2 t = relative(truth[i], truth[j]), o = relative(odo[i], odo[j]);
    const double len = s[j] - s[i];
    wt += std::hypot(t.x - o.x, t.y - o.y) / len;
    wh += std::abs(angle_diff(t.theta, o.theta)) * 180.0 / kPi / len;
    ++d.windows;
  }
  if (d.windows > 0) {
    d.per_m_pct = 100.0 * wt / d.windows;
    d.heading_deg_per_m = wh / d.windows;
  }
  return d;
}

double gyro_scale_error(const std::vector<HeadingSample>& rates,
                        const std::vector<HeadingSample>& truth) {
  if (rates.size() < 2 || truth.size() < 2) return 0.0;
  // the truth's unwrapped heading, and when it first turned
  std::vector<double> th(truth.size(), 0.0);
  for (size_t i = 1; i < truth.size(); ++i)
    th[i] = th[i - 1] + angle_diff(truth[i].theta, truth[i - 1].theta);
  size_t k = truth.size() - 1;
  for (size_t i = 0; i < truth.size(); ++i)
    if (std::abs(th[i]) > kPi / 180.0) {
      k = i;
      break;
    }
  // from half a second before that (the bias from the rates before it) to the end
  const int64_t t0 = std::max(truth.front().utime, truth[k].utime - 500'000);
  while (k > 0 && truth[k].utime > t0) --k;
  const double turned = th.back() - th[k];
  if (std::abs(turned) < kPi / 2) return 0.0;
  double bias = 0;
  int nb = 0;
  for (const auto& r : rates)
    if (r.utime < t0) bias += r.theta, ++nb;
  if (nb > 0) bias /= nb;
  double integrated = 0;
  for (size_t i = 1; i < rates.size(); ++i) {
    if (rates[i - 1].utime < t0 || rates[i].utime > truth.back().utime) continue;
    integrated += ((rates[i - 1].theta + rates[i].theta) / 2 - bias) *
                  static_cast<double>(rates[i].utime - rates[i - 1].utime) * 1e-6;
  }
  return integrated / turned;
}

OdometryScales odometry_scales(const std::vector<double>& t, const std::vector<Pose2>& truth,
                               const std::vector<Pose2>& odo, double sample_s) {
  if (t.size() != truth.size() || t.size() != odo.size())
    throw std::invalid_argument("odometry_scales: series differ in length");
  OdometryScales k;
  double lt = 0, lo = 0, ht = 0, ho = 0;
  size_t k0 = 0;
  for (size_t i = 1; i < t.size(); ++i) {
    ht += angle_diff(truth[i].theta, truth[i - 1].theta);
    ho += angle_diff(odo[i].theta, odo[i - 1].theta);
    if (t[i] - t[k0] < sample_s) continue;
    lt += distance(truth[k0], truth[i]), lo += distance(odo[k0], odo[i]);
    k0 = i;
  }
  if (lt > 0.1) k.distance = lo / lt;
  if (std::abs(ht) > kPi / 4) k.heading = ho / ht;
  return k;
}

}  // namespace mbot::evals
