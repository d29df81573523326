// Whether a log's lidar angles follow the convention SLAM assumes (a beam's bearing is
// angle_sign * theta; the course's lidar_t counts clockwise, angle_sign -1). A robot that turns by
// +d sees the world turn by -d; in a lidar of the other convention (mounted upside down, another
// driver, the course's earlier RPLIDAR_LASER logs) it turns by +d, and SLAM then builds a
// mirrored, diverging map without a word. Checked on the turns of the log: the rotation that best
// aligns two scans' range profiles, against the odometry's.
#pragma once

#include <vector>

#include "common/geometry.hpp"
#include "common/laser_scan.hpp"

namespace mbot::slam {

struct ConventionCheck {
  int turns = 0;     ///< scan pairs with a turn big enough to judge (0.1..1 rad, little travel)
  int agree = 0;     ///< the scans saw the odometry's turn (in SLAM's angle convention)
  int reversed = 0;  ///< the scans saw it mirrored: the other convention
  /// Enough judged turns (some fit neither way: travel, clutter), and most of those mirrored.
  bool looks_reversed() const {
    const int judged = agree + reversed;
    return judged >= 3 && reversed * 10 >= judged * 8;
  }
};

/// scans and odometry in the robot's clock (odometry sorted by time); angle_sign as SLAM's.
ConventionCheck check_scan_convention(const std::vector<const LaserScan*>& scans,
                                      const std::vector<TimedPose>& odometry, double angle_sign);

/// The same scan in the other convention (every angle negated).
void flip_angles(LaserScan& s);

}  // namespace mbot::slam
