// Clock offset by yaw-rate matching.
#include "common/clock_align.hpp"

#include <algorithm>
#include <cmath>

#include "common/median.hpp"

namespace mbot {

namespace {
bool heading_at(const std::vector<HeadingSample>& v, int64_t t, double& out) {
  if (v.size() < 2 || t < v.front().utime || t > v.back().utime) return false;
  auto it = std::lower_bound(v.begin(), v.end(), t,
                             [](const HeadingSample& a, int64_t x) { return a.utime < x; });
  if (it == v.begin()) return out = it->theta, true;
  auto a = it - 1;
  if (it->utime - a->utime > 300'000) return false;
  const double s = static_cast<double>(t - a->utime) / static_cast<double>(it->utime - a->utime);
  out = a->theta + s * angle_diff(it->theta, a->theta);
  return true;
}
}  // namespace

int64_t refine_clock_offset(const std::vector<HeadingSample>& robot,
                            const std::vector<HeadingSample>& ref, int64_t coarse, int64_t window,
                            int64_t step, int64_t dt) {
  if (robot.size() < 10 || ref.size() < 10) return coarse;
  // robot yaw rates on a regular grid
  std::vector<std::pair<int64_t, double>> rates;
  const int64_t half = std::max<int64_t>(dt / 2, 1);
  for (int64_t t = robot.front().utime; t + dt <= robot.back().utime;) {
    double a, b;
    if (heading_at(robot, t, a) && heading_at(robot, t + dt, b))
      rates.push_back({t, angle_diff(b, a)});
    // the next grid point, or past a gap in the samples straight to the first one after it (a
    // log's clock may jump: the grid must not walk the gap)
    auto next = std::upper_bound(robot.begin(), robot.end(), t,
                                 [](int64_t x, const HeadingSample& s) { return x < s.utime; });
    if (next == robot.end()) break;
    t = next->utime - t > half ? next->utime : t + half;
  }
  double best = INFINITY;
  int64_t best_d = coarse;
  for (int64_t d = coarse - window; d <= coarse + window; d += step) {
    double cost = 0;
    int n = 0;
    for (const auto& [t, r] : rates) {
      double a, b;
      if (!heading_at(ref, t + d, a) || !heading_at(ref, t + d + dt, b)) continue;
      const double e = angle_diff(b, a) - r;
      cost += e * e;
      ++n;
    }
    if (n > 20 && cost / n < best) best = cost / n, best_d = d;
  }
  return best_d;
}

int64_t align_clocks(const ClockSamples& s) {
  int64_t offset = 0;
  if (!s.robot_lag.empty())
    offset = static_cast<int64_t>(median(s.robot_lag) - median(s.reference_lag));
  if (!s.reference_heading.empty())
    offset = refine_clock_offset(s.robot_heading, s.reference_heading, offset);
  return offset;
}

double gyro_scale_to_rad(const std::vector<HeadingSample>& rates,
                         const std::vector<HeadingSample>& ref) {
  double gi = 0, ti = 0;
  for (size_t i = 1; i < rates.size(); ++i)
    gi += std::abs(rates[i - 1].theta) * (rates[i].utime - rates[i - 1].utime) * 1e-6;
  for (size_t i = 1; i < ref.size(); ++i)
    ti += std::abs(angle_diff(ref[i].theta, ref[i - 1].theta));
  return std::abs(gi * kPi / 180 - ti) < std::abs(gi - ti) ? kPi / 180 : 1.0;
}

std::vector<HeadingSample> integrate_gyro(const std::vector<HeadingSample>& rates, double scale) {
  std::vector<HeadingSample> h;
  double a = 0;
  for (size_t i = 0; i < rates.size(); ++i) {
    if (i) a += rates[i - 1].theta * scale * (rates[i].utime - rates[i - 1].utime) * 1e-6;
    h.push_back({rates[i].utime, wrap_angle(a)});
  }
  return h;
}

}  // namespace mbot
