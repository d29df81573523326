// eval movingai: pure octile A* (jump point search) on Moving AI benchmarks against their
// optimal lengths. Target: no mismatch (relative tolerance 1e-5).
#include <fmt/format.h>

#include <filesystem>

#include "evals/eval_common.hpp"
#include "planning/astar.hpp"
#include "planning/movingai.hpp"

namespace mbot::evals {

namespace {

using json = nlohmann::json;

int run_movingai(const std::vector<std::string>& maps, const std::vector<std::string>& scens,
                 const std::string& json_path, const std::function<double()>& wall_s) {
  if (maps.size() != scens.size()) throw std::invalid_argument("give one --scen per --map");
  json per = json::array();
  int64_t problems = 0, mismatches = 0, expansions = 0;
  double total_us = 0;
  for (size_t m = 0; m < maps.size(); ++m) {
    const auto grid = planning::read_movingai_map(maps[m]);
    const auto sf = planning::read_movingai_scen(scens[m]);
    if (sf.items.empty()) throw std::runtime_error(scens[m] + ": no scenarios");
    planning::AStar astar;
    int64_t mm = 0, ex = 0;
    double us = 0;
    for (const auto& s : sf.items) {
      const double t0 = wall_s();
      const auto r = astar.plan(grid, s.sx, s.sy, s.gx, s.gy);
      us += (wall_s() - t0) * 1e6;
      ex += r.expansions;
      const double len = r.found ? r.length : -1;
      if (!r.found || std::abs(len - s.optimal) > 1e-5 * std::max(1.0, s.optimal)) {
        if (mm < 3)
          fmt::print("  mismatch {}: ({},{})->({},{}) optimal {} got {} {}\n", maps[m], s.sx, s.sy,
                     s.gx, s.gy, s.optimal, len, r.reason);
        ++mm;
      }
    }
    const double n = static_cast<double>(sf.items.size());
    fmt::print(
        "{:<40} {:>6} problems {:>4} mismatches  {:8.1f} us/search  {:6.1f} ns/expansion  ({} bad "
        "lines)\n",
        std::filesystem::path(maps[m]).filename().string(), sf.items.size(), mm, us / n,
        us * 1000.0 / std::max<int64_t>(1, ex), sf.bad_lines);
    per.push_back({{"map", std::filesystem::path(maps[m]).filename().string()},
                   {"problems", sf.items.size()},
                   {"mismatches", mm},
                   {"mean_search_us", us / n},
                   {"ns_per_expansion", us * 1000.0 / std::max<int64_t>(1, ex)}});
    problems += static_cast<int64_t>(sf.items.size());
    mismatches += mm;
    expansions += ex;
    total_us += us;
  }
  write_json({{"problems", problems},
              {"mismatches", mismatches},
              {"mean_search_us", total_us / std::max<int64_t>(1, problems)},
              {"ns_per_expansion", total_us * 1000.0 / std::max<int64_t>(1, expansions)},
              {"maps", per}},
             json_path);
  fmt::print("movingai: {} problems, {} mismatches\n", problems, mismatches);
  return mismatches == 0 ? 0 : 1;
}

struct MovingAiArgs {
  std::vector<std::string> maps, scens;
  std::string json_path;
  EvalSettings cfg;  ///< none bound: --config is accepted like everywhere
  std::function<double()> wall_s;
};

int run_movingai_eval(const MovingAiArgs& a) {
  auto maps = a.maps, scens = a.scens;
  if (maps.empty()) {
    for (const auto& e :
         std::filesystem::directory_iterator(std::string(MBOT_SHARED_DIR) + "/data/movingai"))
      if (e.path().extension() == ".map")
        maps.push_back(e.path().string()), scens.push_back(e.path().string() + ".scen");
    std::sort(maps.begin(), maps.end());
    std::sort(scens.begin(), scens.end());
  }
  return run_movingai(maps, scens, a.json_path, a.wall_s);
}

}  // namespace

void add_movingai_eval(CLI::App& app, EvalContext& ctx) {
  auto a = std::make_shared<MovingAiArgs>();
  a->wall_s = ctx.wall_s;
  auto* sub = add_eval(app, ctx, "movingai", "pure octile A* on Moving AI benchmarks", a,
                       run_movingai_eval);
  sub->add_option("--map", a->maps,
                  "Moving AI .map (repeatable); default: all in ../shared/data/movingai");
  sub->add_option("--scen", a->scens, ".scen for each --map");
}

}  // namespace mbot::evals
