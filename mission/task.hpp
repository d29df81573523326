// Competition tasks as files (config/tasks/*.toml): which task (1 navigate, 2 deliver, 3 explore,
// 4 warehouse), the world it runs in, waypoints, a search region, the drop zone, the pallets and
// the time limit, and how a seed varies the start pose and the pallet placement. A user writes a
// new task without code; `./mbot mission TASK_FILE` and `./mbot eval tasks` run them.
#pragma once

#include <cstdint>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/geometry.hpp"
#include "sim/world.hpp"

namespace mbot::mission {

enum class TaskKind { kNavigate = 1, kDeliver = 2, kExplore = 3, kWarehouse = 4 };
const char* task_kind_name(TaskKind k);

struct TaskError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Region {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< axis-aligned, x0 < x1, y0 < y1 (world frame)
  bool contains(double x, double y) const { return x >= x0 && x <= x1 && y >= y0 && y <= y1; }
};

struct TaskSpec {
  TaskKind kind = TaskKind::kNavigate;
  std::string name;        ///< the file's stem unless given
  std::string world_path;  ///< resolved against the task file's folder; "" = the embedded maze
  double time_limit_s = 180;  ///< for the whole task (with laps: the file's limit per lap)
  bool start_known = true;       ///< false: global localization first (task 2)
  bool map_given = true;         ///< tasks 1 and 2: the robot has the world's map
  std::vector<Pose2> waypoints;  ///< task 1, world frame (theta unused); every lap's, in order
  /// Task 1: the file's waypoints visited this many times in order before home (a patrol; the
  /// soak's long runs). waypoints holds them all; time_limit_s is the file's times the laps.
  int laps = 1;
  std::optional<Region> search;  ///< task 2: where the pallet is
  std::string zone = "drop";     ///< the world's drop zone by name
  int stack = 0;                 ///< pallets that must end up stacked (task 4: 2)
  int pallet_count = 1;          ///< pallets to deliver (the rules say; task 4: 3)
  /// Task 4: where pallets are put down in the zone (world frame; theta: the direction the robot
  /// faces putting one down). The first `stack` pallets go on spots[0], one on another, the
  /// rest on spots[1], spots[2], ...
  std::vector<Pose2> spots;
  std::optional<std::vector<sim::Pallet>> pallets;  ///< replaces the world's pallets
  // per seed (seed 1 is the file as written)
  double start_jitter_m = 0.0, start_jitter_rad = 0.0;
  bool place_pallets_in_search = false;  ///< seeds draw the pallet's pose in the search region
  double pallet_jitter_m = 0.0, pallet_jitter_rad = 0.0;  ///< or move each pallet by up to this
};

/// Loads a task file. Throws TaskError naming the file and the problem.
TaskSpec load_task(const std::string& path);
TaskSpec parse_task(const std::string& toml_text, const std::string& base_dir,
                    const std::string& source_name);

/// The world of a task for one seed: the task's pallets, the start moved by up to the jitter and
/// (place_pallets_in_search) the pallet drawn in the search region, both kept clear of walls,
/// each other and the start. Seed 1 is the file unchanged. Throws TaskError when no placement
/// fits (after many draws) or when the zone is not in the world.
sim::World task_world(const TaskSpec& t, const sim::World& base, uint64_t seed);
/// The world a task runs in for a seed: its world file (or the embedded maze) through task_world.
sim::World load_task_world(const TaskSpec& t, uint64_t seed);

/// The world's zone of that name; throws TaskError when there is none.
const sim::Zone& find_zone(const sim::World& w, const std::string& name);

}  // namespace mbot::mission
