// A* search, cost grid and path post-processing.
#include "planning/astar.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>

#include "common/distance_transform.hpp"

namespace mbot::planning {

uint64_t next_version() {
  static std::atomic<uint64_t> v{0};
  return ++v;
}

CostGrid make_cost_grid(const OccupancyGrid& g, const DistanceGridOptions& o) {
  CostGrid c;
  c.version = next_version();
  c.width = g.width, c.height = g.height, c.resolution = g.resolution, c.origin_x = g.origin_x,
  c.origin_y = g.origin_y;
  // The map's edge counts as a wall (the robot cannot leave the map): pad by one obstacle cell.
  const int pw = g.width + 2, ph = g.height + 2;
  std::vector<uint8_t> site(static_cast<size_t>(pw) * ph, 1);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const int8_t v = g.at(x, y);
      site[static_cast<size_t>(y + 1) * pw + x + 1] =
          v > o.occupied_threshold || (o.unknown_is_obstacle && v == 0);
    }
  // Clearance is physical: from a cell's centre to the nearest point of an obstacle cell's
  // square, not to its centre. On the lattice of half cells (cell x spans 2x..2x+2, its centre
  // at 2x+1) the nearest point of a union of squares to a centre is always a lattice point, so
  // the exact Euclidean transform of the squares' lattice points gives it exactly.
  const int lw = 2 * pw + 1, lh = 2 * ph + 1;
  std::vector<uint8_t> lattice(static_cast<size_t>(lw) * lh, 0);
  for (int y = 0; y < ph; ++y)
    for (int x = 0; x < pw; ++x) {
      if (!site[static_cast<size_t>(y) * pw + x]) continue;
      for (int ly = 2 * y; ly <= 2 * y + 2; ++ly)
        std::fill_n(lattice.begin() + static_cast<ptrdiff_t>(ly) * lw + 2 * x, 3, uint8_t{1});
    }
  const auto d2 = squared_distance_transform(lattice, lw, lh);
  c.distance.resize(g.cells.size());
  c.blocked.resize(g.cells.size());
  const double r_cells = o.robot_radius / g.resolution;
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const size_t pi = static_cast<size_t>(y + 1) * pw + x + 1,
                   li = static_cast<size_t>(2 * y + 3) * lw + 2 * x + 3,
                   i = static_cast<size_t>(y) * g.width + x;
      const double d = std::sqrt(static_cast<double>(d2[li])) / 2.0;
      c.distance[i] = static_cast<float>(d * g.resolution);
      c.blocked[i] = site[pi] || d < r_cells;
    }
  return c;
}

uint64_t AStar::make_key(double f, double h) {
  uint64_t b;
  std::memcpy(&b, &f, sizeof b);
  const uint64_t q = static_cast<uint64_t>(std::min(4095.0, std::max(0.0, h * 4.0)));
  return (b & ~uint64_t{0xfff}) | q;
}

void AStar::heap_push(const Entry& e) {
  size_t i = heap_.size();
  heap_.push_back(e);
  Entry* h = heap_.data();
  while (i > 0) {
    const size_t p = (i - 1) / 4;
    if (!(e.key < h[p].key)) break;
    h[i] = h[p];
    i = p;
  }
  h[i] = e;
}

AStar::Entry AStar::heap_pop() {
  Entry* h = heap_.data();
  const Entry top = h[0];
  const Entry last = heap_.back();
  heap_.pop_back();
  const size_t n = heap_.size();
  if (n == 0) return top;
  size_t i = 0;
  for (;;) {
    const size_t c = 4 * i + 1;
    if (c >= n) break;
    size_t best = c;
    uint64_t bk = h[c].key;
    const size_t end = std::min(c + 4, n);
    for (size_t k = c + 1; k < end; ++k) {
      const bool lt = h[k].key < bk;
      best = lt ? k : best;
      bk = lt ? h[k].key : bk;
    }
    if (!(bk < last.key)) break;
    h[i] = h[best];
    i = best;
  }
  h[i] = last;
  return top;
}

void AStar::prepare(const CostGrid& grid) {
  if (grid.version != 0 && prepared_version_ == grid.version && pw_ == grid.width + 2 &&
      ph_ == grid.height + 2 && moves_.size() == static_cast<size_t>(pw_) * ph_)
    return;
  pw_ = grid.width + 2, ph_ = grid.height + 2;
  std::vector<uint8_t> free(static_cast<size_t>(pw_) * ph_, 0);
  for (int y = 0; y < grid.height; ++y)
    for (int x = 0; x < grid.width; ++x)
      free[static_cast<size_t>(y + 1) * pw_ + x + 1] =
          !grid.blocked[static_cast<size_t>(y) * grid.width + x];
  moves_.assign(free.size(), 0);
  static constexpr int dxs[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int dys[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  for (int y = 1; y + 1 < ph_; ++y)
    for (int x = 1; x + 1 < pw_; ++x) {
      const size_t c = static_cast<size_t>(y) * pw_ + x;
      if (!free[c]) continue;
      uint8_t m = 0;
      for (int k = 0; k < 8; ++k) {
        const size_t nb = static_cast<size_t>(y + dys[k]) * pw_ + x + dxs[k];
        if (!free[nb]) continue;
        if (k >= 4 && (!free[static_cast<size_t>(y) * pw_ + x + dxs[k]] ||
                       !free[static_cast<size_t>(y + dys[k]) * pw_ + x]))
          continue;
        m |= static_cast<uint8_t>(1u << k);
      }
      moves_[c] = m;
    }
  free_ = std::move(free);
  jps_ready_ = false;  // its tables are built on first use
  nodes_.assign(free_.size(), Node{0.0, -1, 0});
  gen_ = 0;
  prepared_version_ = grid.version;
}

AStarResult AStar::plan(const CostGrid& grid, int sx, int sy, int gx, int gy,
                        const AStarOptions& o) {
  AStarResult r;
  const int w = grid.width, h = grid.height;
  auto in = [&](int x, int y) { return x >= 0 && y >= 0 && x < w && y < h; };
  if (w <= 0 || h <= 0 || grid.blocked.size() != static_cast<size_t>(w) * h)
    return r.reason = "empty map", r;
  if (!in(sx, sy)) return r.reason = "start outside the map", r;
  if (!in(gx, gy)) return r.reason = "goal outside the map", r;
  if (w > 65000 || h > 65000) return r.reason = "map too large (over 65000 cells a side)", r;
  if (grid.blocked[static_cast<size_t>(sy) * w + sx])
    return r.reason = "start is in collision (inside an obstacle or closer than the robot radius)",
           r;
  if (grid.blocked[static_cast<size_t>(gy) * w + gx])
    return r.reason = "goal is in collision (inside an obstacle or closer than the robot radius)",
           r;
  prepare(grid);
  if (++gen_ >= 0x7fffffffu) {  // wrapped: reset stamps
    for (auto& n : nodes_) n.stamp = 0;
    gen_ = 1;
  }
  const int pw = pw_;
  const int32_t s = (sy + 1) * pw + sx + 1, goal = (gy + 1) * pw + gx + 1;
  const bool prox = o.proximity_weight > 0 && !grid.distance.empty();
  heap_.clear();
  nodes_[s] = {0.0, -1, gen_ * 2};
  const double h0 = octile(gx - sx, gy - sy);
  heap_.push_back({make_key(h0, h0), static_cast<uint16_t>(sx + 1), static_cast<uint16_t>(sy + 1)});
  r.jps = o.jump_points && !prox;
  if (r.jps) {
    r.found = search_jps(goal, gx, gy, r);
    heap_.clear();
  } else {
    r.found = search_plain(grid, goal, gx, gy, o, prox, r);
  }
  if (!r.found) {
    r.reason = "no path: the goal is not reachable from the start";
    return r;
  }
  reconstruct(goal, r);
  return r;
}

bool AStar::search_plain(const CostGrid& grid, int32_t goal, int gx, int gy, const AStarOptions& o,
                         bool prox, AStarResult& r) {
  const uint32_t open_stamp = gen_ * 2, closed_stamp = gen_ * 2 + 1;
  const int pw = pw_, w = grid.width;
  auto extra = [&](int32_t pc) {
    const int px = pc % pw - 1, py = pc / pw - 1;
    const double d = grid.distance[static_cast<size_t>(py) * w + px];
    if (d >= o.band) return 0.0;
    return o.proximity_weight * std::pow((o.band - d) / o.band, o.exponent);
  };
  const int32_t off[8] = {1, -1, pw, -pw, pw + 1, -pw + 1, pw - 1, -pw - 1};
  static constexpr int dxs[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int dys[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  Node* nodes = nodes_.data();
  const uint8_t* moves = moves_.data();
  while (!heap_.empty()) {
    const Entry e = heap_pop();
    const int32_t c = e.y * pw + e.x;
    Node& cn = nodes[c];
    if (cn.stamp == closed_stamp) continue;  // stale entry (lazy deletion)
    cn.stamp = closed_stamp;
    ++r.expansions;
    if (c == goal) return true;
    const int cx = e.x - 1, cy = e.y - 1;
    uint8_t m = moves[c];
    while (m) {
      const int k = __builtin_ctz(m);
      m &= static_cast<uint8_t>(m - 1);
      const int32_t nb = c + off[k];
      Node& nn = nodes[nb];
      if (nn.stamp == closed_stamp) continue;
      const double step = k >= 4 ? kSqrt2 : 1.0;
      double ng = cn.g + step;
      if (prox) ng += step * extra(nb);
      if (nn.stamp == open_stamp && ng >= nn.g) continue;
      nn = {ng, c, open_stamp};
      const int nx = cx + dxs[k], ny = cy + dys[k];
      const double hn = octile(gx - nx, gy - ny);
      heap_push(
          {make_key(ng + hn, hn), static_cast<uint16_t>(nx + 1), static_cast<uint16_t>(ny + 1)});
    }
  }
  return false;
}

void AStar::reconstruct(int32_t goal, AStarResult& r) const {
  const Node* nodes = nodes_.data();
  const int pw = pw_;
  r.cost = nodes[goal].g;
  // The parent chain holds every cell (plain A*) or the jump points, between which the path runs
  // straight or diagonally: count, then fill back to front.
  size_t count = 1;
  for (int32_t c = goal; nodes[c].parent != -1; c = nodes[c].parent) {
    const int32_t p = nodes[c].parent;
    count += static_cast<size_t>(std::max(std::abs(c % pw - p % pw), std::abs(c / pw - p / pw)));
  }
  r.cells.resize(count);
  size_t k = count;
  int diagonal = 0;
  for (int32_t c = goal;; c = nodes[c].parent) {
    const int x = c % pw - 1, y = c / pw - 1;
    r.cells[--k] = {x, y};
    const int32_t p = nodes[c].parent;
    if (p == -1) break;
    const int px = p % pw - 1, py = p / pw - 1;
    const int ux = (px > x) - (px < x), uy = (py > y) - (py < y);  // toward the parent
    const int steps = std::max(std::abs(px - x), std::abs(py - y));
    if (ux && uy) diagonal += steps;
    for (int i = 1; i < steps; ++i) r.cells[--k] = {x + i * ux, y + i * uy};
  }
  r.length = static_cast<double>(count - 1 - diagonal) + kSqrt2 * diagonal;
}

namespace {
bool in_grid(const CostGrid& g, int cx, int cy) {
  return cx >= 0 && cy >= 0 && cx < g.width && cy < g.height;
}
double dist_at(const CostGrid& g, int cx, int cy) {
  return static_cast<double>(g.distance[static_cast<size_t>(cy) * g.width + cx]);
}

// Samples the segment (x0, y0)-(x1, y1) every `step` cells, both ends included, and calls
// f(t, x, y, cx, cy) with each sample's cell (which may lie outside the grid). Stops as soon as f
// returns false, and then returns false.
template <class F>
bool for_each_sample(const CostGrid& g, double x0, double y0, double x1, double y1, double step,
                     F&& f) {
  const double len = std::hypot(x1 - x0, y1 - y0);
  const int steps = std::max(1, static_cast<int>(std::ceil(len / (g.resolution * step))));
  for (int i = 0; i <= steps; ++i) {
    const double t = static_cast<double>(i) / steps;
    const double x = x0 + t * (x1 - x0), y = y0 + t * (y1 - y0);
    const int cx = static_cast<int>(std::floor((x - g.origin_x) / g.resolution));
    const int cy = static_cast<int>(std::floor((y - g.origin_y) / g.resolution));
    if (!f(t, x, y, cx, cy)) return false;
  }
  return true;
}

double segment_clearance(const CostGrid& g, double x0, double y0, double x1, double y1) {
  double best = 1e9;
  const bool inside =
      for_each_sample(g, x0, y0, x1, y1, 0.25, [&](double, double, double, int cx, int cy) {
        if (!in_grid(g, cx, cy)) return false;
        best = std::min(best, dist_at(g, cx, cy));
        return true;
      });
  return inside ? best : 0.0;
}

bool shortcut_ok(const CostGrid& g, const std::vector<std::pair<int, int>>& cells, size_t i,
                 size_t j, double clearance) {
  auto cell_d = [&](size_t k) { return dist_at(g, cells[k].first, cells[k].second); };
  const double x0 = g.origin_x + (cells[i].first + 0.5) * g.resolution,
               y0 = g.origin_y + (cells[i].second + 0.5) * g.resolution,
               x1 = g.origin_x + (cells[j].first + 0.5) * g.resolution,
               y1 = g.origin_y + (cells[j].second + 0.5) * g.resolution;
  return for_each_sample(g, x0, y0, x1, y1, 0.25, [&](double t, double, double, int cx, int cy) {
    if (!in_grid(g, cx, cy)) return false;
    const size_t k = i + static_cast<size_t>(std::lround(t * static_cast<double>(j - i)));
    double raw = cell_d(k);
    if (k > i) raw = std::min(raw, cell_d(k - 1));
    if (k < j) raw = std::min(raw, cell_d(k + 1));
    return dist_at(g, cx, cy) + 1e-9 >= std::min(clearance, raw);
  });
}
}  // namespace

std::pair<int, int> nearest_free(const CostGrid& c, int x, int y, int max_ring) {
  auto free_at = [&](int nx, int ny) {
    return nx >= 0 && ny >= 0 && nx < c.width && ny < c.height &&
           !c.blocked[static_cast<size_t>(ny) * c.width + nx];
  };
  if (free_at(x, y)) return {x, y};
  for (int r = 1; r <= max_ring; ++r)
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx)
        if (std::max(std::abs(dx), std::abs(dy)) == r && free_at(x + dx, y + dy))
          return {x + dx, y + dy};
  return {-1, -1};
}

std::vector<Pose2> simplify_path(const CostGrid& g, const std::vector<std::pair<int, int>>& cells,
                                 double clearance) {
  std::vector<Pose2> out;
  if (cells.empty()) return out;
  auto wx = [&](int cx) { return g.origin_x + (cx + 0.5) * g.resolution; };
  auto wy = [&](int cy) { return g.origin_y + (cy + 0.5) * g.resolution; };
  size_t i = 0;
  out.push_back({wx(cells[0].first), wy(cells[0].second), 0});
  while (i + 1 < cells.size()) {
    // farthest j whose straight segment keeps the clearance, or, where the cells it replaces
    // come closer to an obstacle, at least their clearance at the same place along the way (so
    // leaving a start near a wall does not license skimming walls further on)
    size_t best = i + 1;
    for (size_t j = i + 2; j < cells.size(); ++j) {
      if (shortcut_ok(g, cells, i, j, clearance))
        best = j;
      else if (j > best + 8)
        break;
    }
    i = best;
    out.push_back({wx(cells[i].first), wy(cells[i].second), 0});
  }
  for (size_t k = 0; k + 1 < out.size(); ++k)
    out[k].theta = std::atan2(out[k + 1].y - out[k].y, out[k + 1].x - out[k].x);
  if (out.size() >= 2) out.back().theta = out[out.size() - 2].theta;
  return out;
}

double path_clearance(const CostGrid& g, const std::vector<Pose2>& path) {
  if (path.empty()) return 0;
  double best = segment_clearance(g, path[0].x, path[0].y, path[0].x, path[0].y);
  for (size_t i = 1; i < path.size(); ++i)
    best = std::min(best, segment_clearance(g, path[i - 1].x, path[i - 1].y, path[i].x, path[i].y));
  return best;
}

double wide_corridor_clearance(const CostGrid& g, const std::vector<Pose2>& path, double want) {
  double best = std::numeric_limits<double>::infinity();
  if (path.size() < 2 || g.distance.empty()) return best;
  const int rc = static_cast<int>(std::ceil(want / g.resolution));
  const double need = want + g.resolution;
  for (size_t i = 1; i < path.size(); ++i) {
    const Pose2 &a = path[i - 1], &b = path[i];
    for_each_sample(g, a.x, a.y, b.x, b.y, 0.5, [&](double, double x, double y, int cx, int cy) {
      if (std::hypot(x - path.front().x, y - path.front().y) < want ||
          std::hypot(x - path.back().x, y - path.back().y) < want || !in_grid(g, cx, cy))
        return true;  // near the ends or outside: not judged
      bool wide = false;
      for (int dy = -rc; dy <= rc && !wide; ++dy)
        for (int dx = -rc; dx <= rc && !wide; ++dx) {
          if (!in_grid(g, cx + dx, cy + dy) || std::hypot(dx, dy) * g.resolution > want) continue;
          wide = dist_at(g, cx + dx, cy + dy) >= need;
        }
      if (wide) best = std::min(best, dist_at(g, cx, cy));
      return true;
    });
  }
  return best;
}

}  // namespace mbot::planning
