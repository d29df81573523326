// Laser scan helpers.
#include "common/laser_scan.hpp"

namespace mbot {

void spread_beam_times(LaserScan& scan, int64_t period, bool end_at_utime) {
  const int64_t n = static_cast<int64_t>(scan.ranges.size());
  const int64_t t0 = end_at_utime ? scan.utime - period : scan.utime;
  scan.times.resize(n);
  for (int64_t i = 0; i < n; ++i) scan.times[i] = t0 + period * i / n;
}

}  // namespace mbot
