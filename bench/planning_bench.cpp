// Planning benchmarks on the Moving AI maps of ../shared/data/movingai (pure octile, no corner
// cutting). Each iteration answers every scenario of the map once; the reported time is per search.
//   astar/<map>     our planner (jump point search in the pure case), path cells included
//   textbook/<map>  the baseline: textbook A* (std::priority_queue, binary heap, lazy
//                   deletion, 8-connected, octile heuristic, one vector of g per search)
// Running both in one process makes the ratio robust to a noisy machine.
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <queue>
#include <string>
#include <vector>

#include "planning/astar.hpp"
#include "planning/movingai.hpp"

using namespace mbot;
using namespace mbot::planning;

namespace {

struct Problem {
  CostGrid grid;
  ScenarioFile scen;
};

const Problem& problem(const std::string& name) {
  static std::map<std::string, Problem> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    const std::string d = std::string(MBOT_SHARED_DIR) + "/data/movingai/";
    Problem p{read_movingai_map(d + name + ".map"), read_movingai_scen(d + name + ".map.scen")};
    it = cache.emplace(name, std::move(p)).first;
  }
  return it->second;
}

double octile(int dx, int dy) {
  dx = std::abs(dx), dy = std::abs(dy);
  return std::max(dx, dy) + (std::sqrt(2.0) - 1) * std::min(dx, dy);
}

// Textbook A*: what a course solution would write (kept deliberately plain).
double textbook_astar(const CostGrid& g, int sx, int sy, int gx, int gy) {
  const int w = g.width, h = g.height;
  std::vector<double> cost(static_cast<size_t>(w) * h, INFINITY);
  std::vector<char> closed(cost.size(), 0);
  using E = std::pair<double, int>;
  std::priority_queue<E, std::vector<E>, std::greater<E>> open;
  auto free = [&](int x, int y) {
    return x >= 0 && y >= 0 && x < w && y < h && !g.blocked[static_cast<size_t>(y) * w + x];
  };
  cost[sy * w + sx] = 0;
  open.push({octile(gx - sx, gy - sy), sy * w + sx});
  static constexpr int dx[8] = {1, -1, 0, 0, 1, 1, -1, -1}, dy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  while (!open.empty()) {
    const int i = open.top().second;
    open.pop();
    if (closed[i]) continue;
    closed[i] = 1;
    const int x = i % w, y = i / w;
    if (x == gx && y == gy) return cost[i];
    for (int k = 0; k < 8; ++k) {
      const int nx = x + dx[k], ny = y + dy[k];
      if (!free(nx, ny) || (k >= 4 && (!free(nx, y) || !free(x, ny)))) continue;
      const int j = ny * w + nx;
      const double c = cost[i] + (k >= 4 ? std::sqrt(2.0) : 1.0);
      if (c < cost[j]) cost[j] = c, open.push({c + octile(gx - nx, gy - ny), j});
    }
  }
  return -1;
}

void BM_astar(benchmark::State& st, const std::string& map) {
  const auto& p = problem(map);
  AStar a;
  double len = 0;
  for (auto _ : st)
    for (const auto& q : p.scen.items) {
      const auto r = a.plan(p.grid, q.sx, q.sy, q.gx, q.gy);
      len += r.length;
      benchmark::DoNotOptimize(r.cells.data());
    }
  benchmark::DoNotOptimize(len);
  st.SetItemsProcessed(static_cast<int64_t>(st.iterations() * p.scen.items.size()));
}

void BM_textbook(benchmark::State& st, const std::string& map) {
  const auto& p = problem(map);
  double len = 0;
  for (auto _ : st)
    for (const auto& q : p.scen.items) len += textbook_astar(p.grid, q.sx, q.sy, q.gx, q.gy);
  benchmark::DoNotOptimize(len);
  st.SetItemsProcessed(static_cast<int64_t>(st.iterations() * p.scen.items.size()));
}

}  // namespace

int main(int argc, char** argv) {
  for (const char* m : {"maze512-1-0", "8room_000", "random512-10-0"}) {
    benchmark::RegisterBenchmark((std::string("astar/") + m).c_str(), BM_astar, std::string(m))
        ->Unit(benchmark::kMillisecond)
        ->MinTime(2.0);
    benchmark::RegisterBenchmark((std::string("textbook/") + m).c_str(), BM_textbook,
                                 std::string(m))
        ->Unit(benchmark::kMillisecond)
        ->MinTime(2.0);
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
