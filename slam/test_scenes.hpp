// Small synthetic worlds and scans for the SLAM library's unit tests.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "common/geometry.hpp"
#include "common/occupancy_grid.hpp"
#include "slam/scan.hpp"

namespace mbot::slam::test {

/// Draws a wall from (x0, y0) to (x1, y1) as occupied cells.
inline void draw_wall(OccupancyGrid& g, double x0, double y0, double x1, double y1) {
  for (double t = 0; t <= 1.0; t += 0.5 * g.resolution / std::hypot(x1 - x0, y1 - y0 + 1e-9)) {
    const int cx = g.cell_x(x0 + t * (x1 - x0)), cy = g.cell_y(y0 + t * (y1 - y0));
    if (g.in_bounds(cx, cy)) g.at(cx, cy) = 100;
  }
}

/// n beams over a full turn from pose p, ray-cast on g (hits within max_range).
inline std::vector<BeamPoint> scan_from(const OccupancyGrid& g, const Pose2& p, int n,
                                        double max_range = 5.0) {
  std::vector<BeamPoint> b;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * kPi * i / n;
    double r = 0;
    while (r < max_range) {
      const double x = p.x + r * std::cos(p.theta + a), y = p.y + r * std::sin(p.theta + a);
      const int cx = g.cell_x(x), cy = g.cell_y(y);
      if (!g.in_bounds(cx, cy) || g.at(cx, cy) > 0) break;
      r += 0.005;
    }
    b.push_back({0, 0, static_cast<float>(r * std::cos(a)), static_cast<float>(r * std::sin(a)),
                 r < max_range});
  }
  return b;
}

/// The scan `scan_from` sees from p as the lidar sends it at time t: ranges and the course's beam
/// angles (clockwise, SlamOptions::angle_sign -1).
inline LaserScan course_scan(const OccupancyGrid& g, const Pose2& p, int n, int64_t t) {
  LaserScan sc;
  sc.utime = t;
  for (const auto& b : scan_from(g, p, n)) {
    sc.ranges.push_back(std::hypot(b.x, b.y));
    sc.thetas.push_back(-std::atan2(b.y, b.x));
  }
  return sc;
}

/// A 5.1 x 4.1 m room with three square pillars (the pallet room's layout). From near a corner
/// most of a scan looks the same from the place turned half a turn about the room's centre.
inline OccupancyGrid pillar_room() {
  OccupancyGrid g(120, 100, 0.05, -3.0, -2.5, -100);
  draw_wall(g, -2.5, -2.05, 2.6, -2.05), draw_wall(g, 2.6, -2.05, 2.6, 2.05);
  draw_wall(g, 2.6, 2.05, -2.5, 2.05), draw_wall(g, -2.5, 2.05, -2.5, -2.05);
  auto pillar = [&](double cx, double cy, double h) {
    draw_wall(g, cx - h, cy - h, cx + h, cy - h), draw_wall(g, cx + h, cy - h, cx + h, cy + h);
    draw_wall(g, cx + h, cy + h, cx - h, cy + h), draw_wall(g, cx - h, cy + h, cx - h, cy - h);
  };
  pillar(-1.15, 1.0, 0.25), pillar(-0.35, -0.4, 0.3), pillar(1.1, 0.6, 0.25);
  return g;
}

}  // namespace mbot::slam::test
