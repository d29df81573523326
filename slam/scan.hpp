// Laser scans as the SLAM library sees them, input checking, and moving-scan correction.
//
// Beam angles follow the course's lidar_t: the world angle of beam i is
// pose.theta + angle_sign * thetas[i] with angle_sign = -1 for the RPLidar (clockwise). CARMEN
// readers convert their counter-clockwise angles to the same convention.
// Moving-scan correction: the robot moves while the lidar spins, so each beam is cast from the
// pose interpolated at that beam's own time between the two odometry poses that bracket the scan.
#pragma once

#include <cstdint>
#include <vector>

#include "common/geometry.hpp"
#include "common/laser_scan.hpp"

namespace mbot::slam {

struct ScanStats {
  int64_t beams = 0, nonfinite = 0, nonpositive = 0, too_short = 0;
  void add(const ScanStats& o) {
    beams += o.beams, nonfinite += o.nonfinite, nonpositive += o.nonpositive,
        too_short += o.too_short;
  }
  int64_t dropped() const { return nonfinite + nonpositive + too_short; }
};

/// Drops beams with NaN/inf range or angle, zero or negative ranges and ranges below min_range,
/// and counts them.
LaserScan sanitize(const LaserScan& in, float min_range, ScanStats* stats);

/// Beam endpoints in the frame of `ref` (the pose at the scan's reference time), each beam cast
/// from its own interpolated pose. Points with range >= max_range are returned at max_range with
/// hit = false (they only clear space).
struct BeamPoint {
  float ox, oy;  ///< beam origin in the reference frame
  float x, y;    ///< endpoint in the reference frame
  bool hit;
};
/// p0/p1 bracket the scan (odometry or any pose source); ref_utime picks the reference pose.
std::vector<BeamPoint> beams_in_reference_frame(const LaserScan& scan, const TimedPose& p0,
                                                const TimedPose& p1, int64_t ref_utime,
                                                double max_range, double angle_sign = -1.0);

}  // namespace mbot::slam
