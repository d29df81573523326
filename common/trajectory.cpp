// Timed pose series.
#include "common/trajectory.hpp"

#include <algorithm>

namespace mbot {

bool pose_at(const std::vector<TimedPose>& v, int64_t t, Pose2& out, int64_t max_gap_us) {
  if (v.empty() || t < v.front().utime || t > v.back().utime) return false;
  auto it = std::lower_bound(v.begin(), v.end(), t,
                             [](const TimedPose& a, int64_t x) { return a.utime < x; });
  if (it == v.begin()) return out = it->pose, true;
  auto a = it - 1;
  if (it->utime - a->utime > max_gap_us) return false;
  out = interpolate(a->pose, a->utime, it->pose, it->utime, t);
  return true;
}

void sort_by_time(std::vector<TimedPose>& v) {
  std::stable_sort(v.begin(), v.end(),
                   [](const TimedPose& a, const TimedPose& b) { return a.utime < b.utime; });
}

}  // namespace mbot
