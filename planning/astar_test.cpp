// A*: optimality against Dijkstra on seeded random grids, Moving AI scenarios, no corner cutting,
// clear reasons for bad queries, and the distance grid.
#include "planning/astar.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <queue>
#include <random>

#include "planning/movingai.hpp"

namespace mbot::planning {
namespace {

CostGrid random_grid(std::mt19937& rng, int w, int h, double density) {
  CostGrid g;
  g.width = w, g.height = h;
  g.blocked.resize(static_cast<size_t>(w) * h);
  std::uniform_real_distribution<double> u(0, 1);
  for (auto& b : g.blocked) b = u(rng) < density;
  return g;
}

// Plain Dijkstra with the same move rules (8-connected, no corner cutting).
double dijkstra(const CostGrid& g, int sx, int sy, int gx, int gy) {
  const int w = g.width, h = g.height;
  std::vector<double> d(static_cast<size_t>(w) * h, INFINITY);
  using E = std::pair<double, int>;
  std::priority_queue<E, std::vector<E>, std::greater<E>> q;
  d[sy * w + sx] = 0;
  q.push({0, sy * w + sx});
  const int dx[8] = {1, -1, 0, 0, 1, 1, -1, -1}, dy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  auto free = [&](int x, int y) {
    return x >= 0 && y >= 0 && x < w && y < h && !g.blocked[y * w + x];
  };
  while (!q.empty()) {
    auto [c, i] = q.top();
    q.pop();
    if (c > d[i]) continue;
    const int x = i % w, y = i / w;
    for (int k = 0; k < 8; ++k) {
      const int nx = x + dx[k], ny = y + dy[k];
      if (!free(nx, ny)) continue;
      if (k >= 4 && (!free(nx, y) || !free(x, ny))) continue;
      const double nc = c + (k >= 4 ? std::sqrt(2.0) : 1.0);
      if (nc < d[ny * w + nx]) d[ny * w + nx] = nc, q.push({nc, ny * w + nx});
    }
  }
  return d[gy * w + gx];
}

// Every step of a cell path is one legal move: to a free 8-neighbour, diagonals with both sides
// free.
void expect_legal_path(const CostGrid& g, const AStarResult& r, int t) {
  auto free = [&](int x, int y) {
    return x >= 0 && y >= 0 && x < g.width && y < g.height && !g.blocked[y * g.width + x];
  };
  double len = 0;
  for (size_t i = 1; i < r.cells.size(); ++i) {
    const auto [x0, y0] = r.cells[i - 1];
    const auto [x1, y1] = r.cells[i];
    const int dx = x1 - x0, dy = y1 - y0;
    ASSERT_TRUE(std::abs(dx) <= 1 && std::abs(dy) <= 1 && (dx || dy)) << t << " step " << i;
    ASSERT_TRUE(free(x1, y1)) << t << " step " << i;
    if (dx && dy) {
      ASSERT_TRUE(free(x0 + dx, y0) && free(x0, y0 + dy)) << t << " corner cut " << i;
    }
    len += dx && dy ? std::sqrt(2.0) : 1.0;
  }
  EXPECT_NEAR(len, r.length, 1e-9) << t;
}

TEST(AStar, MatchesDijkstraOnRandomGrids) {
  std::mt19937 rng(5);
  AStar a;
  int found = 0;
  for (int t = 0; t < 1000; ++t) {
    const auto g = random_grid(rng, 2 + rng() % 60, 2 + rng() % 60, (rng() % 45) / 100.0);
    std::uniform_int_distribution<int> X(0, g.width - 1), Y(0, g.height - 1);
    int sx = X(rng), sy = Y(rng), gx = X(rng), gy = Y(rng);
    if (g.blocked[sy * g.width + sx] || g.blocked[gy * g.width + gx]) continue;
    const double ref = dijkstra(g, sx, sy, gx, gy);
    for (bool jps : {true, false}) {
      AStarOptions o;
      o.jump_points = jps;
      const auto r = a.plan(g, sx, sy, gx, gy, o);
      ASSERT_EQ(r.found, std::isfinite(ref)) << t;
      EXPECT_EQ(r.jps, jps);
      if (!r.found) continue;
      found += jps;
      EXPECT_NEAR(r.length, ref, 1e-9) << t << (jps ? " (jump points)" : " (plain)");
      EXPECT_NEAR(r.cost, ref, 1e-9) << t;
      EXPECT_EQ(r.cells.front(), std::make_pair(sx, sy));
      EXPECT_EQ(r.cells.back(), std::make_pair(gx, gy));
      expect_legal_path(g, r, t);
    }
  }
  EXPECT_GT(found, 300);
}

TEST(AStar, JumpPointsOnlyWithoutProximityCost) {
  CostGrid g;
  g.width = 10, g.height = 10;
  g.blocked.assign(100, 0);
  g.distance.assign(100, 0.1f);
  AStarOptions o;
  o.proximity_weight = 2.0;
  AStar a;
  const auto r = a.plan(g, 0, 0, 9, 9, o);
  ASSERT_TRUE(r.found);
  EXPECT_FALSE(r.jps);
  EXPECT_TRUE(a.plan(g, 0, 0, 9, 9).jps);
}

TEST(AStar, NeverCutsCorners) {
  CostGrid g;
  g.width = 2, g.height = 2;
  g.blocked = {0, 1, 1, 0};  // the only way from (0,0) to (1,1) is a corner cut
  AStar a;
  const auto r = a.plan(g, 0, 0, 1, 1);
  EXPECT_FALSE(r.found);
  EXPECT_NE(r.reason.find("no path"), std::string::npos);
}

TEST(AStar, BadQueriesGetAClearReason) {
  CostGrid g;
  g.width = 3, g.height = 3;
  g.blocked = {0, 0, 0, 0, 1, 0, 0, 0, 0};
  AStar a;
  EXPECT_NE(a.plan(g, -1, 0, 2, 2).reason.find("start outside"), std::string::npos);
  EXPECT_NE(a.plan(g, 0, 0, 5, 2).reason.find("goal outside"), std::string::npos);
  EXPECT_NE(a.plan(g, 1, 1, 2, 2).reason.find("start is in collision"), std::string::npos);
  EXPECT_NE(a.plan(g, 0, 0, 1, 1).reason.find("goal is in collision"), std::string::npos);
  EXPECT_NE(a.plan(CostGrid{}, 0, 0, 0, 0).reason.find("empty map"), std::string::npos);
}

TEST(AStar, MovingAiScenariosAreOptimal) {
  const std::string d = std::string(MBOT_SHARED_DIR) + "/data/movingai/";
  const auto g = read_movingai_map(d + "arena.map");
  const auto s = read_movingai_scen(d + "arena.map.scen");
  ASSERT_FALSE(s.items.empty());
  AStar a;
  for (const auto& q : s.items) {
    const auto r = a.plan(g, q.sx, q.sy, q.gx, q.gy);
    ASSERT_TRUE(r.found);
    EXPECT_NEAR(r.length, q.optimal, 1e-5 * std::max(1.0, q.optimal));
  }
}

TEST(DistanceGrid, RobotRadiusBlocksCellsNearWallsAndTheMapEdge) {
  OccupancyGrid m(20, 10, 0.05, 0, 0, -100);
  for (int y = 0; y < 10; ++y) m.at(10, y) = 100;  // a wall at x = 10
  DistanceGridOptions o;
  o.robot_radius = 0.1;  // 2 cells
  const auto c = make_cost_grid(m, o);
  // Distances are physical: from a cell's centre to the wall cell's face, half a cell nearer
  // than its centre.
  EXPECT_TRUE(c.blocked[5 * 20 + 9]);   // 0.5 cells from the wall's face
  EXPECT_TRUE(c.blocked[5 * 20 + 8]);   // 1.5 cells: 0.075 m
  EXPECT_FALSE(c.blocked[5 * 20 + 7]);  // 2.5 cells
  EXPECT_TRUE(c.blocked[5 * 20 + 0]);   // next to the map edge
  EXPECT_NEAR(c.distance[5 * 20 + 5], 0.225, 1e-6);
  // Diagonally the nearest point is the obstacle square's corner.
  OccupancyGrid one(15, 15, 0.05, 0, 0, -100);
  one.at(4, 4) = 100;
  const auto d = make_cost_grid(one, o);
  EXPECT_NEAR(d.distance[7 * 15 + 7], 0.05 * std::hypot(2.5, 2.5), 1e-6);
  EXPECT_NEAR(d.distance[4 * 15 + 6], 0.05 * 1.5, 1e-6);
  EXPECT_NEAR(d.distance[6 * 15 + 7], 0.05 * std::hypot(2.5, 1.5), 1e-6);
}

// The course's narrow-gap test with the gap drawn as another year's map draws it: a gap as wide
// as the robot (0.2 m between the walls' faces, its cells' centres 0.1 m and more from the
// middle row) has no path; one cell wider has.
TEST(DistanceGrid, AGapAsWideAsTheRobotHasNoPath) {
  for (int gap : {4, 5}) {
    OccupancyGrid m(30, 20, 0.05, 0, 0, -100);
    for (int y = 0; y < 20; ++y)
      if (y < 8 || y >= 8 + gap) m.at(15, y) = 100;
    DistanceGridOptions o;
    o.robot_radius = 0.1;
    const auto c = make_cost_grid(m, o);
    AStar astar;
    const auto r = astar.plan(c, 5, 10, 25, 10, AStarOptions{});
    EXPECT_EQ(r.found, gap == 5) << gap << " cells: " << r.reason;
  }
}

TEST(MovingAi, MalformedFilesAreClearErrors) {
  EXPECT_THROW(read_movingai_map("/nonexistent.map"), std::runtime_error);
  const auto p = std::string(::testing::TempDir()) + "/bad.map";
  FILE* f = fopen(p.c_str(), "w");
  fputs("type octile\nheight 3\nwidth 3\nmap\n...\n..\n", f);
  fclose(f);
  EXPECT_THROW(read_movingai_map(p), std::runtime_error);
}

}  // namespace
}  // namespace mbot::planning
