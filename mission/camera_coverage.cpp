// What the camera has looked at (camera_coverage.hpp).
#include "mission/camera_coverage.hpp"

#include <algorithm>
#include <cmath>

namespace mbot::mission {

namespace {

bool same_geometry(const OccupancyGrid& a, const OccupancyGrid& b) {
  return a.width == b.width && a.height == b.height && a.resolution == b.resolution &&
         a.origin_x == b.origin_x && a.origin_y == b.origin_y;
}

}  // namespace

template <typename F>
void CameraCoverage::cast(const OccupancyGrid& map, double x, double y, double a0, double a1,
                          F&& visit) const {
  // rays close enough that neighbours are at most half a cell apart at the range's end
  const double res = map.resolution, da = 0.5 * res / o_.range_m, step = 0.5 * res;
  const int rays = std::max(1, static_cast<int>(std::ceil((a1 - a0) / da)));
  for (int i = 0; i <= rays; ++i) {
    const double a = a0 + (a1 - a0) * i / rays, ux = std::cos(a), uy = std::sin(a);
    int last = -1;
    for (double r = 0; r <= o_.range_m; r += step) {
      const int cx = map.cell_x(x + r * ux), cy = map.cell_y(y + r * uy);
      if (!map.in_bounds(cx, cy) || map.at(cx, cy) > o_.wall) break;
      const int k = cy * map.width + cx;
      if (k != last) visit(k);
      last = k;
    }
  }
}

void CameraCoverage::adopt(const OccupancyGrid& map) {
  if (same_geometry(map, geom_) && !looked_.empty()) return;
  OccupancyGrid g(map.width, map.height, map.resolution, map.origin_x, map.origin_y);
  g.cells.clear();
  g.cells.shrink_to_fit();
  std::vector<uint8_t> l(static_cast<size_t>(map.width) * map.height, 0);
  if (!looked_.empty()) {
    for (int cy = 0; cy < map.height; ++cy)
      for (int cx = 0; cx < map.width; ++cx) {
        const int ox = geom_.cell_x(map.center_x(cx)), oy = geom_.cell_y(map.center_y(cy));
        if (geom_.in_bounds(ox, oy))
          l[static_cast<size_t>(cy) * map.width + cx] =
              looked_[static_cast<size_t>(oy) * geom_.width + ox];
      }
  }
  geom_ = std::move(g);
  looked_ = std::move(l);
}

void CameraCoverage::mark(const OccupancyGrid& map, const Pose2& pose) {
  adopt(map);
  const double h = o_.half_angle_deg * kPi / 180;
  cast(map, pose.x, pose.y, pose.theta - h, pose.theta + h,
       [&](int k) { looked_[static_cast<size_t>(k)] = 1; });
}

bool CameraCoverage::looked(const OccupancyGrid& map, double x, double y) const {
  if (!same_geometry(map, geom_) || looked_.empty()) return false;
  const int cx = map.cell_x(x), cy = map.cell_y(y);
  return map.in_bounds(cx, cy) && looked_[static_cast<size_t>(cy) * map.width + cx] != 0;
}

std::vector<uint8_t> CameraCoverage::hiding(const OccupancyGrid& map, double hx,
                                            double hy) const {
  const bool have = same_geometry(map, geom_) && !looked_.empty();
  const double rad = std::min(hx, hy);
  const int k = static_cast<int>(std::floor(rad / map.resolution + 0.5));
  std::vector<uint8_t> out(static_cast<size_t>(map.width) * map.height, 0);
  for (int cy = 0; cy < map.height; ++cy)
    for (int cx = 0; cx < map.width; ++cx) {
      if (map.at(cx, cy) >= 0) continue;
      bool free = true;
      for (int dy = -k; dy <= k && free; ++dy)
        for (int dx = -k; dx <= k && free; ++dx) {
          if (std::hypot(dx, dy) * map.resolution > rad + 1e-9) continue;
          const int x = cx + dx, y = cy + dy;
          const size_t i = static_cast<size_t>(y) * map.width + x;
          free = map.in_bounds(x, y) && map.at(x, y) <= o_.wall && !(have && looked_[i]);
        }
      out[static_cast<size_t>(cy) * map.width + cx] = free ? 1 : 0;
    }
  return out;
}

int CameraCoverage::in_view(const OccupancyGrid& map, const std::vector<uint8_t>& hiding,
                            double x, double y) const {
  std::vector<uint8_t> counted(hiding.size(), 0);
  int n = 0;
  cast(map, x, y, -kPi, kPi, [&](int k) {
    const size_t i = static_cast<size_t>(k);
    if (hiding[i] && !counted[i]) ++n, counted[i] = 1;
  });
  return n;
}

double CameraCoverage::looked_fraction(const OccupancyGrid& map) const {
  const bool have = same_geometry(map, geom_) && !looked_.empty();
  size_t known = 0, seen = 0;
  for (size_t i = 0; i < map.cells.size(); ++i) {
    if (map.cells[i] >= 0) continue;
    ++known;
    if (have && looked_[i]) ++seen;
  }
  return known ? static_cast<double>(seen) / static_cast<double>(known) : 0.0;
}

}  // namespace mbot::mission
