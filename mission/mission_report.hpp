// A task's judge and report: what the simulator's truth says about a finished (or timed-out)
// mission, the same whether the mission ran in-process (`./mbot eval tasks`) or as the mission
// process over LCM (`./mbot mission`). report.json's keys are issue 12's contract.
#pragma once

#include <algorithm>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/stop_latency.hpp"
#include "mission/task.hpp"
#include "mission/task_machine.hpp"
#include "planning/mission.hpp"
#include "sim/warehouse.hpp"

namespace mbot::mission {

struct TaskReport {
  std::string task, world, file;
  int task_number = 0;
  uint64_t seed = 0;
  bool success = false;
  double time_s = 0;
  int delivered = 0, stacked = 0, collisions = 0, pushes = 0, drops = 0;
  int near = 0;                        ///< pallets inside the zone within 0.15 m of its centre
  double home_err_m = -1;              ///< -1: the task does not return home
  double placement_err_m = -1;         ///< worst delivered pallet's distance from the zone centre
  std::vector<double> waypoint_err_m;  ///< true pose error at each waypoint reached
  std::string failure;                 ///< empty on success
  std::string final_state;
  double coverage = -1;  ///< task 3
  /// The robot's stop when its commands stopped (the simulator's truth; empty in process and
  /// on a robot): the silences of MBOT_MOTOR_COMMAND / MBOT_WHEEL_PWM of 0.6 s or more.
  std::vector<CommandGap> command_gaps;
  std::optional<double> stop_latency_s;  ///< the worst of them; nullopt: none
  // for the picture
  std::vector<Pose2> truth;
  std::vector<std::vector<Pose2>> plans;
  std::vector<KnownPallet> seen;
  std::vector<sim::Pallet> true_pallets;
  std::vector<std::string> log;
  OccupancyGrid map;  ///< the map the robot had (given, or SLAM's in the world frame)
  /// task 3: the reachable cells that map does not have free (world frame)
  planning::Unexplored unexplored;
};
nlohmann::json report_json(const TaskReport& r);

/// Tasks 3 and 4 map from scratch in the start frame (task 4's zone and spots are given in it);
/// tasks 1 and 2 localize on the given map (the world frame).
bool explores(const TaskSpec& t);
TaskSpec task_in_frame(const TaskSpec& t, const sim::World& w);
std::vector<sim::Zone> zones_in_frame(const TaskSpec& t, const sim::World& w);
/// The map a team hands the robot for tasks 1 and 2 (one it mapped itself): the world's free
/// space reachable from the start stays free; what lies beyond the walls is unknown.
OccupancyGrid given_map(const sim::World& w);

/// A path for the picture, bounded however long the run (a patrol drives for hours): a point
/// each step_m moved; when it holds max_points, every other point goes and the step doubles.
class ThinnedPath {
 public:
  explicit ThinnedPath(double step_m = 0.02, size_t max_points = 50000)
      : step_(step_m), max_(std::max<size_t>(max_points, 2)) {}
  void add(const Pose2& p);
  const std::vector<Pose2>& points() const { return points_; }
  double step_m() const { return step_; }

 private:
  double step_;
  size_t max_;
  std::vector<Pose2> points_;
};

/// What the judge reads at the end: the truth (world frame) and the machine.
struct JudgeInputs {
  double time_s = 0;
  int collisions = 0, pushes = 0, drops = 0;
  Pose2 robot;                            ///< true pose at the end
  std::vector<sim::PalletState> pallets;  ///< true, at the end
  std::vector<double> waypoint_err_m;     ///< true error at each waypoint reached
  std::vector<std::string> events;        ///< what the simulator saw (wall contacts)
  double success_radius = 0.05;           ///< home and waypoints
  /// task 3: SLAM's map at the end (the start frame), for the coverage of the reachable free
  /// space, counted with this robot radius (planning::MissionOptions)
  const OccupancyGrid* slam_map = nullptr;
  double coverage_robot_radius = 0.12, min_coverage = 0.98;
};
/// Fills r from the truth: success by issue 12's table, the failure said in words.
void judge_task(const TaskSpec& task, const sim::World& world, const TaskMachine& machine,
                const JudgeInputs& in, TaskReport& r);

/// out_dir/report.json, map.png and status.log, and the one-line verdict on stdout ("mission:
/// SUCCESS in 73.0 s of sim time, ..."; what_else: e.g. the wall time).
void write_task_outputs(const TaskSpec& task, const sim::World& world, const TaskReport& r,
                        const std::string& out_dir, const std::string& what_else = "");

/// map.png: the map, the true path, the plans, the pallets seen (crosses) and true (squares), the
/// drop zone and the waypoints.
void save_task_png(const TaskSpec& task, const sim::World& world, const TaskReport& r,
                   const std::string& path);

}  // namespace mbot::mission
