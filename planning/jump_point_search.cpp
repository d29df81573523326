// Jump point search (Harabor & Grastien 2014) for AStar (astar.hpp): the pure octile case.
#include <algorithm>
#include <cmath>

#include "planning/astar.hpp"

namespace mbot::planning {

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
  uint64_t *seen = seen_.data(), *closed = closed_.data();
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
      static constexpr int8_t all[8][2] = {{1, 0}, {-1, 0}, {0, 1},  {0, -1},
                                           {1, 1}, {1, -1}, {-1, 1}, {-1, -1}};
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
                               : jump_straight(cx, cy,
                                               ux > 0   ? 0
                                               : ux < 0 ? 1
                                               : uy > 0 ? 2
                                                        : 3,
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
      heap_push({make_key(ng + hj, hj), static_cast<uint16_t>(jx), static_cast<uint16_t>(jy)});
    }
  }
  return false;
}

}  // namespace mbot::planning
