// Moving AI Lab grid benchmark files: .map (type octile; '.', 'G', 'S' passable) and .scen
// (version 1; bucket map w h sx sy gx gy optimal_length). x = column, y = row. And the course's
// A* test poses files.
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

/// The course's A* test poses (botlab astar/*_poses.txt): a count, then per line
/// "start_x start_y goal_x goal_y should_find_a_path". Throws std::runtime_error naming the file
/// and the line when the count is bad (negative, over 100000) or a line is malformed.
struct CourseQuery {
  double sx, sy, gx, gy;
  bool should_exist;
};
std::vector<CourseQuery> read_course_poses(const std::string& path);

}  // namespace mbot::planning
