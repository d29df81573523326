// One lidar revolution, as the simulator produces it and SLAM consumes it (lidar_t on the bus:
// common/messages_lcm.hpp converts). Beam angles follow the course's lidar_t: the world angle of
// beam i is pose.theta + angle_sign * thetas[i] with angle_sign = -1 for the RPLidar (clockwise).
#pragma once

#include <cstdint>
#include <vector>

namespace mbot {

struct LaserScan {
  int64_t utime = 0;  ///< the scan's time (the simulator: its first beam)
  std::vector<float> ranges, thetas;
  std::vector<int64_t> times;      ///< per beam; empty = all at utime
  std::vector<float> intensities;  ///< per beam; may be empty
};

/// Spreads the beams of a scan evenly over the period before (end_at_utime) or after its utime:
/// beam i at t0 + period * i / n. The course's RPLidar driver stamps every beam of a revolution
/// within ~0.2 ms although the lidar takes the whole period to turn; spread times let the
/// moving-scan correction undo the distortion of turning while scanning.
void spread_beam_times(LaserScan& scan, int64_t period_us, bool end_at_utime);

}  // namespace mbot
