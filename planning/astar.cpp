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
}  // namespace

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
  const double h0 = octile(gx - sx, gy - sy);
  heap_.push_back({make_key(h0, h0), static_cast<uint16_t>(sx + 1),
                   static_cast<uint16_t>(sy + 1)});
  r.jps = o.jump_points && !prox;
  if (r.jps) {
    r.found = search_jps(goal, gx, gy, r);
    heap_.clear();
  }
  while (!r.jps && !heap_.empty()) {
    const Entry e = heap_pop();
    const int32_t c = e.y * pw + e.x;
    Node& cn = nodes[c];
    if (cn.stamp == closed_stamp) continue;  // stale entry (lazy deletion)
    cn.stamp = closed_stamp;
    ++r.expansions;
    if (c == goal) {
      r.found = true;
      break;
    }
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
      heap_push({make_key(ng + hn, hn), static_cast<uint16_t>(nx + 1),
                 static_cast<uint16_t>(ny + 1)});
    }
  }
  if (!r.found) {
    r.reason = "no path: the goal is not reachable from the start";
    return r;
  }
  r.cost = nodes[goal].g;
  // The parent chain holds every cell (plain A*) or the jump points, between which the path runs
  // straight or diagonally: count, then fill back to front.
  size_t count = 1;
  for (int32_t c = goal; nodes[c].parent != -1; c = nodes[c].parent) {
    const int32_t p = nodes[c].parent;
    count += static_cast<size_t>(
        std::max(std::abs(c % pw - p % pw), std::abs(c / pw - p / pw)));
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
  return r;
}

// Jump point search on the padded grid without corner cutting. A diagonal step needs both side
// cells free, so diagonal moves have no forced neighbours; a straight move has one where a side
// cell is free but the cell behind it is not (that side cell, and the diagonal past it, can only
// be reached optimally through here). Straight jumps scan the precomputed stop bits.
namespace {
inline int scan_up(const uint64_t* bits, int from) {  // first set bit >= from (one exists)
  int w = from >> 6;
  uint64_t m = bits[w] & (~uint64_t{0} << (from & 63));
  while (!m) m = bits[++w];
  return (w << 6) + __builtin_ctzll(m);
}
inline int scan_down(const uint64_t* bits, int from) {  // last set bit <= from (one exists)
  int w = from >> 6;
  uint64_t m = bits[w] & (~uint64_t{0} >> (63 - (from & 63)));
  while (!m) m = bits[--w];
  return (w << 6) + 63 - __builtin_clzll(m);
}
}  // namespace

bool AStar::jump_straight(int x, int y, int dir, int& ox, int& oy) const {
  switch (dir) {
    case 0:
      ox = scan_up(stop_[0].data() + static_cast<size_t>(y) * words_row_, x + 1), oy = y;
      if (jgy_ == y && jgx_ > x && jgx_ <= ox) return ox = jgx_, true;
      break;
    case 1:
      ox = scan_down(stop_[1].data() + static_cast<size_t>(y) * words_row_, x - 1), oy = y;
      if (jgy_ == y && jgx_ < x && jgx_ >= ox) return ox = jgx_, true;
      break;
    case 2:
      oy = scan_up(stop_[2].data() + static_cast<size_t>(x) * words_col_, y + 1), ox = x;
      if (jgx_ == x && jgy_ > y && jgy_ <= oy) return oy = jgy_, true;
      break;
    default:
      oy = scan_down(stop_[3].data() + static_cast<size_t>(x) * words_col_, y - 1), ox = x;
      if (jgx_ == x && jgy_ < y && jgy_ >= oy) return oy = jgy_, true;
      break;
  }
  return is_free(oy * pw_ + ox);
}

bool AStar::jump_diagonal(int x, int y, int ux, int uy, int& ox, int& oy) const {
  const int pw = pw_;
  const int dx_dir = ux > 0 ? 0 : 1, dy_dir = uy > 0 ? 2 : 3;
  int tx, ty;
  for (;;) {
    const int32_t c = y * pw + x;
    if (!is_free(c + ux) || !is_free(c + uy * pw) || !is_free(c + ux + uy * pw)) return false;
    x += ux, y += uy;
    if ((x == jgx_ && y == jgy_) || jump_straight(x, y, dx_dir, tx, ty) ||
        jump_straight(x, y, dy_dir, tx, ty))
      return ox = x, oy = y, true;
  }
}

void AStar::prepare_jps() {
  if (jps_ready_) return;
  free_bits_.assign((free_.size() + 63) / 64, 0);
  for (size_t i = 0; i < free_.size(); ++i)
    if (free_[i]) free_bits_[i >> 6] |= uint64_t{1} << (i & 63);
  words_row_ = (pw_ + 63) / 64, words_col_ = (ph_ + 63) / 64;
  for (int d = 0; d < 4; ++d)
    stop_[d].assign(static_cast<size_t>(d < 2 ? words_row_ * ph_ : words_col_ * pw_), 0);
  auto fr = [&](int x, int y) { return free_[static_cast<size_t>(y) * pw_ + x] != 0; };
  auto set = [&](int d, int line, int bit) {
    const int words = d < 2 ? words_row_ : words_col_;
    stop_[d][static_cast<size_t>(line) * words + bit / 64] |= uint64_t{1} << (bit % 64);
  };
  for (int y = 0; y < ph_; ++y)
    for (int x = 0; x < pw_; ++x) {
      const bool interior = x > 0 && y > 0 && x + 1 < pw_ && y + 1 < ph_;
      if (!interior || !fr(x, y)) {
        for (int d = 0; d < 4; ++d) set(d, d < 2 ? y : x, d < 2 ? x : y);
        continue;
      }
      // forced neighbour when arriving from behind: a side cell free, the one behind it blocked
      if ((fr(x, y + 1) && !fr(x - 1, y + 1)) || (fr(x, y - 1) && !fr(x - 1, y - 1))) set(0, y, x);
      if ((fr(x, y + 1) && !fr(x + 1, y + 1)) || (fr(x, y - 1) && !fr(x + 1, y - 1))) set(1, y, x);
      if ((fr(x + 1, y) && !fr(x + 1, y - 1)) || (fr(x - 1, y) && !fr(x - 1, y - 1))) set(2, x, y);
      if ((fr(x + 1, y) && !fr(x + 1, y + 1)) || (fr(x - 1, y) && !fr(x - 1, y + 1))) set(3, x, y);
    }
  jps_ready_ = true;
}

bool AStar::search_jps(int32_t goal, int gx, int gy, AStarResult& r) {
  prepare_jps();
  jgx_ = gx + 1, jgy_ = gy + 1;
  const int pw = pw_;
  Node* nodes = nodes_.data();
  seen_.assign((nodes_.size() + 63) / 64, 0);
  closed_.assign(seen_.size(), 0);
  uint64_t* seen = seen_.data();
  uint64_t* closed = closed_.data();
  auto bit = [](const uint64_t* b, int32_t i) { return (b[i >> 6] >> (i & 63)) & 1; };
  auto mark = [](uint64_t* b, int32_t i) { b[i >> 6] |= uint64_t{1} << (i & 63); };
  // A node's arrival direction lives in its stamp field (unused by this search):
  // (ux + 1) | (uy + 1) << 2, or kNoDir at the start.
  constexpr uint32_t kNoDir = 0xff;
  {
    const Entry& e0 = heap_.front();
    const int32_t s = e0.y * pw + e0.x;
    mark(seen, s);
    nodes[s].stamp = kNoDir;
  }
  int8_t ds[8][2];
  while (!heap_.empty()) {
    const Entry e = heap_pop();
    const int cx = e.x, cy = e.y;
    const int32_t c = cy * pw + cx;
    if (bit(closed, c)) continue;
    const Node& cn = nodes[c];
    mark(closed, c);
    ++r.expansions;
    if (c == goal) return true;
    int n = 0;
    if (cn.stamp == kNoDir) {
      static constexpr int8_t all[8][2] = {{1, 0},  {-1, 0}, {0, 1},  {0, -1},
                                           {1, 1},  {1, -1}, {-1, 1}, {-1, -1}};
      for (const auto& d : all) ds[n][0] = d[0], ds[n][1] = d[1], ++n;
    } else {
      const int8_t ux = static_cast<int8_t>(static_cast<int>(cn.stamp & 3) - 1),
                   uy = static_cast<int8_t>(static_cast<int>((cn.stamp >> 2) & 3) - 1);
      if (ux && uy) {
        ds[n][0] = ux, ds[n][1] = 0, ++n;
        ds[n][0] = 0, ds[n][1] = uy, ++n;
        ds[n][0] = ux, ds[n][1] = uy, ++n;
      } else {
        ds[n][0] = ux, ds[n][1] = uy, ++n;
        const int32_t d = ux + uy * pw;
        for (int8_t sgn : {int8_t{1}, int8_t{-1}}) {
          const int8_t sx = uy ? sgn : 0, sy = ux ? sgn : 0;  // perpendicular
          const int32_t sd = sx + sy * pw;
          if (is_free(c + sd) && !is_free(c - d + sd)) {
            ds[n][0] = sx, ds[n][1] = sy, ++n;
            ds[n][0] = static_cast<int8_t>(ux + sx), ds[n][1] = static_cast<int8_t>(uy + sy), ++n;
          }
        }
      }
    }
    const double cg = cn.g;
    for (int i = 0; i < n; ++i) {
      const int ux = ds[i][0], uy = ds[i][1];
      int jx, jy;
      const bool ok = ux && uy ? jump_diagonal(cx, cy, ux, uy, jx, jy)
                               : jump_straight(cx, cy, ux > 0 ? 0 : ux < 0 ? 1 : uy > 0 ? 2 : 3,
                                               jx, jy);
      if (!ok) continue;
      const int32_t j = jy * pw + jx;
      if (bit(closed, j)) continue;
      const double ng = cg + octile(jx - cx, jy - cy);
      Node& jn = nodes[j];
      if (bit(seen, j) && ng >= jn.g) continue;
      mark(seen, j);
      jn.g = ng, jn.parent = c;
      jn.stamp = static_cast<uint32_t>((ux + 1) | (uy + 1) << 2);
      const double hj = octile(jgx_ - jx, jgy_ - jy);
      heap_push({make_key(ng + hj, hj), static_cast<uint16_t>(jx),
                 static_cast<uint16_t>(jy)});
    }
  }
  return false;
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
  const bool inside = for_each_sample(g, x0, y0, x1, y1, 0.25,
                                      [&](double, double, double, int cx, int cy) {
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
      if (shortcut_ok(g, cells, i, j, clearance)) best = j;
      else if (j > best + 8) break;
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
