// Log-odds occupancy mapping.
#include "slam/mapping.hpp"

#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace mbot::slam {

void MapperOptions::validate() const {
  if (hit < 0 || hit > 127) throw std::invalid_argument("mapper hit must be in [0, 127]");
  if (miss < 0 || miss > 127) throw std::invalid_argument("mapper miss must be in [0, 127]");
  if (!(max_range > 0) || !std::isfinite(max_range))
    throw std::invalid_argument("mapper max_range must be > 0");
}

void bresenham(int x0, int y0, int x1, int y1, std::vector<std::pair<int, int>>& out) {
  out.clear();
  const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  int err = dx + dy;
  while (true) {
    out.push_back({x0, y0});
    if (x0 == x1 && y0 == y1) break;
    const int e2 = 2 * err;
    if (e2 >= dy) err += dy, x0 += sx;
    if (e2 <= dx) err += dx, y0 += sy;
  }
}

void Mapper::update(OccupancyGrid& g, const Pose2& pose, const std::vector<BeamPoint>& beams,
                    const std::vector<uint8_t>* frozen) const {
  const uint8_t* fz = frozen && frozen->size() == g.cells.size() ? frozen->data() : nullptr;
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  std::vector<std::pair<int, int>> cells;
  auto add = [&](int cx, int cy, int d) {
    if (!g.in_bounds(cx, cy)) return;
    if (fz && fz[static_cast<size_t>(cy) * g.width + cx]) return;
    int8_t& v = g.at(cx, cy);
    const int nv = std::max(-127, std::min(127, static_cast<int>(v) + d));
    v = static_cast<int8_t>(nv);
  };
  for (const auto& beam : beams) {
    // A beam longer than the mapper's range clears space up to it and marks nothing.
    BeamPoint b = beam;
    const double len = std::hypot(b.x - b.ox, b.y - b.oy);
    if (len > o_.max_range) {
      const double k = o_.max_range / len;
      b.x = b.ox + k * (b.x - b.ox), b.y = b.oy + k * (b.y - b.oy), b.hit = false;
    }
    const double ox = pose.x + c * b.ox - s * b.oy, oy = pose.y + s * b.ox + c * b.oy;
    const double ex = pose.x + c * b.x - s * b.y, ey = pose.y + s * b.x + c * b.y;
    const int x0 = g.cell_x(ox), y0 = g.cell_y(oy), x1 = g.cell_x(ex), y1 = g.cell_y(ey);
    // Guard against absurd rays (a beam far outside the map): clip by skipping.
    if (std::abs(x1 - x0) > 4 * (g.width + g.height) ||
        std::abs(y1 - y0) > 4 * (g.width + g.height))
      continue;
    bresenham(x0, y0, x1, y1, cells);
    const size_t free_n = b.hit ? cells.size() - 1 : cells.size();
    for (size_t i = 0; i < free_n; ++i) add(cells[i].first, cells[i].second, -o_.miss);
    if (b.hit) add(x1, y1, o_.hit);
  }
}

}  // namespace mbot::slam
