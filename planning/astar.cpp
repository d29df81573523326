// A* search, cost grid and path post-processing.
#include "planning/astar.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>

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
  const auto d2 = squared_distance_transform(site, pw, ph);
  c.distance.resize(g.cells.size());
  c.blocked.resize(g.cells.size());
  const double r_cells = o.robot_radius / g.resolution;
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const size_t pi = static_cast<size_t>(y + 1) * pw + x + 1,
                   i = static_cast<size_t>(y) * g.width + x;
      const double d = std::sqrt(static_cast<double>(d2[pi]));
      c.distance[i] = static_cast<float>(d * g.resolution);
      c.blocked[i] = site[pi] || d < r_cells;
    }
  return c;
}

namespace {
constexpr double kSqrt2 = 1.4142135623730951;
inline double octile(int dx, int dy) {
  dx = std::abs(dx), dy = std::abs(dy);
  return dx > dy ? (dx - dy) + kSqrt2 * dy : (dy - dx) + kSqrt2 * dx;
}
struct HeapLess {
  template <class E>
  bool operator()(const E& a, const E& b) const {
    // min-heap on f; ties broken toward larger g (deeper nodes): fewer expansions, same optimum
    return a.f > b.f || (a.f == b.f && a.g < b.g);
  }
};
}  // namespace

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
  free_ = free;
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
  nodes_.assign(free.size(), Node{0.0, -1, 0});
  gen_ = 0;
  prepared_version_ = grid.version;
}

AStarResult AStar::plan(const CostGrid& grid, int sx, int sy, int gx, int gy,
                        const AStarOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  AStarResult r;
  const int w = grid.width, h = grid.height;
  auto in = [&](int x, int y) { return x >= 0 && y >= 0 && x < w && y < h; };
  if (w <= 0 || h <= 0 || grid.blocked.size() != static_cast<size_t>(w) * h)
    return r.reason = "empty map", r;
  if (!in(sx, sy)) return r.reason = "start outside the map", r;
  if (!in(gx, gy)) return r.reason = "goal outside the map", r;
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
  const uint32_t open_stamp = gen_ * 2, closed_stamp = gen_ * 2 + 1;
  const int pw = pw_;
  const int32_t s = (sy + 1) * pw + sx + 1, goal = (gy + 1) * pw + gx + 1;
  const bool prox = o.proximity_weight > 0 && !grid.distance.empty();
  auto extra = [&](int32_t pc) {
    const int px = pc % pw - 1, py = pc / pw - 1;
    const double d = grid.distance[static_cast<size_t>(py) * w + px];
    if (d >= o.band) return 0.0;
    return o.proximity_weight * std::pow((o.band - d) / o.band, o.exponent);
  };
  const int32_t off[8] = {1, -1, pw, -pw, pw + 1, -pw + 1, pw - 1, -pw - 1};
  static constexpr int dxs[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int dys[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  heap_.clear();
  Node* nodes = nodes_.data();
  const uint8_t* moves = moves_.data();
  nodes[s] = {0.0, -1, open_stamp};
  heap_.push_back({octile(gx - sx, gy - sy), 0.0, s});
  r.jps = o.jump_points && !prox;
  if (r.jps) {
    r.found = search_jps(goal, gx, gy, r);
    heap_.clear();
  }
  while (!r.jps && !heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), HeapLess{});
    const Entry e = heap_.back();
    heap_.pop_back();
    const int32_t c = e.node;
    Node& cn = nodes[c];
    if (cn.stamp == closed_stamp || e.g > cn.g) continue;  // stale entry (lazy deletion)
    cn.stamp = closed_stamp;
    ++r.expansions;
    if (c == goal) {
      r.found = true;
      break;
    }
    const int cx = c % pw - 1, cy = c / pw - 1;
    uint8_t m = moves[c];
    while (m) {
      const int k = __builtin_ctz(m);
      m &= static_cast<uint8_t>(m - 1);
      const int32_t nb = c + off[k];
      Node& nn = nodes[nb];
      if (nn.stamp == closed_stamp) continue;
      const double step = k >= 4 ? kSqrt2 : 1.0;
      double ng = e.g + step;
      if (prox) ng += step * extra(nb);
      if (nn.stamp == open_stamp && ng >= nn.g) continue;
      nn = {ng, c, open_stamp};
      const int nx = cx + dxs[k], ny = cy + dys[k];
      heap_.push_back({ng + octile(gx - nx, gy - ny), ng, nb});
      std::push_heap(heap_.begin(), heap_.end(), HeapLess{});
    }
  }
  r.time_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  if (!r.found) {
    r.reason = "no path: the goal is not reachable from the start";
    return r;
  }
  r.cost = nodes[goal].g;
  for (int32_t c = goal; c != -1; c = nodes[c].parent) {
    const int x = c % pw - 1, y = c / pw - 1;
    if (r.jps && !r.cells.empty()) {  // fill in the straight or diagonal run between jump points
      const int lx = r.cells.back().first, ly = r.cells.back().second;
      const int ux = (x > lx) - (x < lx), uy = (y > ly) - (y < ly);
      for (int px = lx + ux, py = ly + uy; px != x || py != y; px += ux, py += uy)
        r.cells.push_back({px, py});
    }
    r.cells.push_back({x, y});
  }
  std::reverse(r.cells.begin(), r.cells.end());
  for (size_t i = 1; i < r.cells.size(); ++i)
    r.length +=
        (r.cells[i].first != r.cells[i - 1].first && r.cells[i].second != r.cells[i - 1].second)
            ? kSqrt2
            : 1.0;
  return r;
}

// Jump point search on the padded grid without corner cutting. A diagonal step needs both side
// cells free, so diagonal moves have no forced neighbours; a straight move has one where a side
// cell is free but the cell behind it is not (that side cell, and the diagonal past it, can only
// be reached optimally through here).
int32_t AStar::jump_straight(int32_t c, int32_t d, int32_t side, int32_t goal) const {
  const uint8_t* f = free_.data();
  for (;;) {
    c += d;
    if (!f[c]) return -1;
    if (c == goal) return c;
    if ((f[c + side] && !f[c - d + side]) || (f[c - side] && !f[c - d - side])) return c;
  }
}

int32_t AStar::jump_diagonal(int32_t c, int32_t dx, int32_t dy, int32_t goal) const {
  const uint8_t* f = free_.data();
  for (;;) {
    if (!f[c + dx] || !f[c + dy] || !f[c + dx + dy]) return -1;
    c += dx + dy;
    if (c == goal) return c;
    if (jump_straight(c, dx, dy, goal) >= 0 || jump_straight(c, dy, dx, goal) >= 0) return c;
  }
}

bool AStar::search_jps(int32_t goal, int gx, int gy, AStarResult& r) {
  const uint32_t open_stamp = gen_ * 2, closed_stamp = gen_ * 2 + 1;
  const int pw = pw_;
  Node* nodes = nodes_.data();
  const uint8_t* f = free_.data();
  int32_t dirs[8];
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), HeapLess{});
    const Entry e = heap_.back();
    heap_.pop_back();
    const int32_t c = e.node;
    Node& cn = nodes[c];
    if (cn.stamp == closed_stamp || e.g > cn.g) continue;
    cn.stamp = closed_stamp;
    ++r.expansions;
    if (c == goal) return true;
    const int cx = c % pw, cy = c / pw;
    int n = 0;
    if (cn.parent < 0) {
      for (int32_t d : {1, -1, pw, -pw, pw + 1, pw - 1, -pw + 1, -pw - 1}) dirs[n++] = d;
    } else {
      const int px = cn.parent % pw, py = cn.parent / pw;
      const int ux = (cx > px) - (cx < px), uy = (cy > py) - (cy < py);
      const int32_t dx = ux, dy = uy * pw;
      if (ux && uy) {
        dirs[n++] = dx, dirs[n++] = dy, dirs[n++] = dx + dy;
      } else {
        const int32_t d = ux ? dx : dy, side = ux ? pw : 1;
        dirs[n++] = d;
        for (int32_t sd : {side, -side})
          if (f[c + sd] && !f[c - d + sd]) dirs[n++] = sd, dirs[n++] = d + sd;
      }
    }
    for (int i = 0; i < n; ++i) {
      const int32_t d = dirs[i];
      const int32_t ddx = (d == 1 || d == pw + 1 || d == -pw + 1)    ? 1
                          : (d == -1 || d == pw - 1 || d == -pw - 1) ? -1
                                                                      : 0;
      const int32_t ddy = (d - ddx) / pw;
      int32_t j;
      if (ddx && ddy) j = jump_diagonal(c, ddx, ddy * pw, goal);
      else j = jump_straight(c, d, ddx ? pw : 1, goal);
      if (j < 0) continue;
      Node& jn = nodes[j];
      if (jn.stamp == closed_stamp) continue;
      const int jx = j % pw, jy = j / pw;
      const double ng = e.g + octile(jx - cx, jy - cy);
      if (jn.stamp == open_stamp && ng >= jn.g) continue;
      jn = {ng, c, open_stamp};
      heap_.push_back({ng + octile(gx + 1 - jx, gy + 1 - jy), ng, j});
      std::push_heap(heap_.begin(), heap_.end(), HeapLess{});
    }
  }
  return false;
}

namespace {
double segment_clearance(const CostGrid& g, double x0, double y0, double x1, double y1) {
  const double len = std::hypot(x1 - x0, y1 - y0);
  const int steps = std::max(1, static_cast<int>(std::ceil(len / (g.resolution * 0.25))));
  double best = 1e9;
  for (int i = 0; i <= steps; ++i) {
    const double t = static_cast<double>(i) / steps;
    const int cx = static_cast<int>(std::floor((x0 + t * (x1 - x0) - g.origin_x) / g.resolution));
    const int cy = static_cast<int>(std::floor((y0 + t * (y1 - y0) - g.origin_y) / g.resolution));
    if (cx < 0 || cy < 0 || cx >= g.width || cy >= g.height) return 0.0;
    best = std::min(best, static_cast<double>(g.distance[static_cast<size_t>(cy) * g.width + cx]));
  }
  return best;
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
    // farthest j whose straight segment keeps the clearance (or at least the cells' own clearance)
    size_t best = i + 1;
    for (size_t j = i + 2; j < cells.size(); ++j) {
      const double need = std::min(
          clearance,
          (double)std::min(
              g.distance[static_cast<size_t>(cells[i].second) * g.width + cells[i].first],
              g.distance[static_cast<size_t>(cells[j].second) * g.width + cells[j].first]));
      if (segment_clearance(g, wx(cells[i].first), wy(cells[i].second), wx(cells[j].first),
                            wy(cells[j].second)) +
              1e-9 >=
          need)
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

}  // namespace mbot::planning
