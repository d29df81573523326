// Moving AI Lab grid benchmark files: .map (type octile; '.', 'G', 'S' passable) and .scen
// (version 1; bucket map w h sx sy gx gy optimal_length). x = column, y = row.
#pragma once

#include <string>
#include <vector>

#include "planning/astar.hpp"

namespace mbot::planning {

/// Throws std::runtime_error naming the file and the problem.
CostGrid read_movingai_map(const std::string& path);

struct Scenario {
  int sx, sy, gx, gy;
  double optimal;
};
struct ScenarioFile {
  std::vector<Scenario> items;
  int bad_lines = 0;
};
ScenarioFile read_movingai_scen(const std::string& path);

}  // namespace mbot::planning
