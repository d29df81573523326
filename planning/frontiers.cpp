// Frontier detection and reachability.
#include "planning/frontiers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <limits>

namespace mbot::planning {

OccupancyGrid fill_ray_gaps(const OccupancyGrid& in, int passes) {
  OccupancyGrid m = in;
  for (int p = 0; p < passes; ++p) {
    OccupancyGrid next = m;
    for (int y = 1; y + 1 < m.height; ++y)
      for (int x = 1; x + 1 < m.width; ++x) {
        if (m.at(x, y) != 0) continue;
        const bool l = m.at(x - 1, y) < 0, r = m.at(x + 1, y) < 0, d = m.at(x, y - 1) < 0,
                   u = m.at(x, y + 1) < 0;
        const int n = l + r + d + u;
        if ((l && r) || (d && u) || n >= 3) next.at(x, y) = -1;
      }
    m = std::move(next);
  }
  return m;
}

std::vector<Frontier> find_frontiers(const OccupancyGrid& m, const FrontierOptions& o) {
  const int w = m.width, h = m.height;
  auto is_frontier = [&](int x, int y) {
    if (m.at(x, y) != 0) return false;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = x + dx, ny = y + dy;
        if ((dx || dy) && m.in_bounds(nx, ny) && m.at(nx, ny) < o.free_threshold) return true;
      }
    return false;
  };
  std::vector<uint8_t> seen(static_cast<size_t>(w) * h, 0);
  std::vector<Frontier> out;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (seen[static_cast<size_t>(y) * w + x] || !is_frontier(x, y)) continue;
      Frontier f;
      std::deque<std::pair<int, int>> q{{x, y}};
      seen[static_cast<size_t>(y) * w + x] = 1;
      while (!q.empty()) {
        auto [cx, cy] = q.front();
        q.pop_front();
        f.cells.push_back({cx, cy});
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int nx = cx + dx, ny = cy + dy;
            if (!m.in_bounds(nx, ny) || seen[static_cast<size_t>(ny) * w + nx] ||
                !is_frontier(nx, ny))
              continue;
            seen[static_cast<size_t>(ny) * w + nx] = 1;
            q.push_back({nx, ny});
          }
      }
      if (static_cast<int>(f.cells.size()) < o.min_cells) continue;
      for (auto [cx, cy] : f.cells) f.cx += m.center_x(cx), f.cy += m.center_y(cy);
      f.cx /= f.cells.size(), f.cy /= f.cells.size();
      out.push_back(std::move(f));
    }
  return out;
}

std::vector<Frontier> reachable_frontiers(const OccupancyGrid& m, const CostGrid& c, int rx, int ry,
                                          const std::vector<Frontier>& all, double search_m,
                                          int wall_logodds) {
  const int k = std::max(1, static_cast<int>(std::ceil(search_m / m.resolution)));
  const int w = c.width, h = c.height;
  std::vector<float> dist(static_cast<size_t>(w) * h, -1.0f);
  std::vector<Frontier> out;
  if (rx < 0 || ry < 0 || rx >= w || ry >= h) return out;
  // BFS (8-connected, unit cost per step is enough to rank and to test reachability)
  std::deque<int> q;
  const int s = ry * w + rx;
  dist[s] = 0;
  q.push_back(s);
  while (!q.empty()) {
    const int i = q.front();
    q.pop_front();
    const int x = i % w, y = i / w;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = x + dx, ny = y + dy;
        if ((!dx && !dy) || nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
        const int j = ny * w + nx;
        if (dist[j] >= 0 || c.blocked[j]) continue;
        if (dx && dy && (c.blocked[y * w + nx] || c.blocked[ny * w + x])) continue;
        dist[j] = dist[i] + ((dx && dy) ? 1.4142f : 1.0f);
        q.push_back(j);
      }
  }
  // The robot at (x0, y0) sees (x1, y1): no wall cell on the straight line between them (a goal
  // across a thin wall from its frontier would be reachable but useless).
  auto sees = [&](int x0, int y0, int x1, int y1) {
    const int n = std::max(std::abs(x1 - x0), std::abs(y1 - y0));
    for (int i = 1; i < n; ++i) {
      const int x = x0 + static_cast<int>(std::lround(static_cast<double>(i) * (x1 - x0) / n));
      const int y = y0 + static_cast<int>(std::lround(static_cast<double>(i) * (y1 - y0) / n));
      if (m.at(x, y) > wall_logodds) return false;
    }
    return true;
  };
  for (const auto& f : all) {
    // goal: among reached cells within search_m of a frontier cell that see it, the one nearest
    // the frontier's centroid.
    double best = std::numeric_limits<double>::infinity();
    std::pair<int, int> goal{-1, -1};
    for (auto [fx, fy] : f.cells) {
      for (int dy = -k; dy <= k; dy += 1)
        for (int dx = -k; dx <= k; dx += 1) {
          const int nx = fx + dx, ny = fy + dy;
          if (nx < 0 || ny < 0 || nx >= w || ny >= h || dist[ny * w + nx] < 0) continue;
          const double d = std::hypot(m.center_x(nx) - f.cx, m.center_y(ny) - f.cy);
          if (d < best && sees(nx, ny, fx, fy)) best = d, goal = {nx, ny};
        }
    }
    if (goal.first < 0) continue;
    Frontier g = f;
    g.goal = goal;
    g.travel = dist[goal.second * w + goal.first] * m.resolution;
    out.push_back(std::move(g));
  }
  return out;
}

}  // namespace mbot::planning
