// The mission layer's state machine: one task (task.hpp) over the stack's parts. It localizes
// (globally, by turning, when the start is unknown), visits waypoints, searches a region for
// pallets by turning at viewpoints, approaches a pallet's opening face, runs the pick routine
// (forklift/pick.hpp), carries the pallet to the drop zone with the carried footprint, puts it
// down, backs out and returns home. Pallets it has seen are obstacles to its planner. Each
// recovery is bounded: a path that cannot be planned or followed is retried a few times, a failed
// pick backs out and approaches again (the pallet pose refreshed by new observations: a pushed
// pallet), a lost localization turns in place to recover, a lift without the load is retried.
// Pure library: poses, the map, pallet observations and the forks' state in; paths for the
// path follower, direct body commands (localizing, searching, picking, backing out) and fork
// commands out.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/geometry.hpp"
#include "common/occupancy_grid.hpp"
#include "common/settings.hpp"
#include "forklift/pallet_detector.hpp"
#include "forklift/pick.hpp"
#include "mission/camera_coverage.hpp"
#include "mission/task.hpp"
#include "planning/planning_server.hpp"

namespace mbot::mission {

struct TaskMachineOptions {
  double goal_tolerance_m = 0.03;    ///< a path's end this close to its goal is reached
  int max_replans = 4;               ///< plans per goal (unplannable or not reached) before failing
  double replan_wait_s = 1.0;        ///< between attempts when no path is found
  double localize_w = 0.8;           ///< rad/s while localizing by turning in place
  double localized_spread_m = 0.05;  ///< particle spread below which the pose is trusted
  double localized_min_fit = 0.7;    ///< and the scan's inlier fraction at it at least this
  int restart_turns = 2;  ///< full turns without a trusted pose before localization restarts
  double localize_timeout_s = 60.0;
  double lost_spread_m = 0.25;  ///< spread above which localization counts as lost
  /// or the scan's inlier fraction at the pose below this (the scan matcher's acceptance: no pose
  /// near the estimate fits; 0, no match tried, says nothing)
  double lost_fit = 0.5;
  int max_relocalizations = 2;  ///< lost localizations recovered on the way to one goal
  double search_spacing_m = 1.2;    ///< task 4: viewpoints this far apart over the map
  double search_w = 0.6;            ///< rad/s while looking around at a viewpoint
  CoverageOptions look;             ///< what the camera counts as looked at (wall: the planner's)
  double staging_m = 0.60;          ///< robot front this far from the face when the pick starts
  double approach_margin_m = 0.05;  ///< clearance beyond the robot radius along the approach
  double body_radius = 0.10;        ///< m from the axle to the robot's front
  double carry_radius = 0.30;       ///< m: the footprint's radius with a pallet on the forks
  double backout_m = 0.30, backout_v = 0.08;
  /// N the lift added to the forks' load (over the empty forks' reading before the insertion,
  /// the carriage's own weight: 0.39 N here): the pallet is on them
  double min_lift_n = 0.3;
  double place_leg_m = 0.30;     ///< straight final leg onto a spot
  double stack_short_m = 0.02;   ///< stop this much short over a stack (the body keeps clear)
  double place_align_m = 0.005;  ///< before putting down, creep along the heading to this close
  double place_align_v = 0.04;   ///< m/s creeping (the path follower stops up to 0.02 m short)
  double release_mm = 105.0;     ///< forks lowered to this to leave a pallet on a stack
  int max_pick_attempts = 3;
  double pallet_moved_m = 0.10;   ///< the pallet's estimate moved this far: approach again
  double pallet_turned_deg = 20;  ///< or turned this much (a far first sighting's yaw is poor)
  forklift::PickOptions pick;
  planning::PlannerOptions planner;  ///< robot_radius is the empty robot's
};
settings::Fields task_machine_fields(TaskMachineOptions& o);

enum class MissionState {
  kExplore,
  kLocalize,
  kNavigate,
  kSearch,
  kApproach,
  kPick,
  kCarry,
  kPlace,
  kBackOut,
  kHome,
  kDone,
  kFailed
};
const char* mission_state_name(MissionState s);

struct MachineInputs {
  double t_s = 0;
  Pose2 odom;              ///< odometry (smooth; the pick routine's frame)
  bool have_pose = false;  ///< pose valid
  Pose2 pose;              ///< map frame (localization / SLAM)
  double spread_m = 0;     ///< localization's particle spread
  double fit = 1;          ///< the last scan's inlier fraction at the pose (scan match)
  bool path_done = false;  ///< the follower finished the last path sent
  bool forks_moving = false;
  double fork_height_mm = 0, fork_load_n = 0;
};

struct MachineOutput {
  bool new_path = false;
  std::vector<Pose2> path;  ///< map frame; empty with new_path: stop following
  bool direct = false;      ///< v, w replace the follower's command
  double v = 0, w = 0;
  std::optional<std::string> fork_command;  ///< a named height
  std::optional<double> fork_mm;            ///< or a height in mm
  bool restart_localization = false;  ///< start global localization again (hypotheses everywhere)
};

struct KnownPallet {
  int id = 0;
  Pose2 pose;  ///< map frame, averaged over observations
  int seen = 0;
  bool delivered = false;
};

/// Cuts the path where it first comes within d of goal (from its end backwards); the new end
/// faces the goal, so a pallet carried d ahead of the axle lands on it.
std::vector<Pose2> stop_short(std::vector<Pose2> path, const Pose2& goal, double d);

class TaskMachine {
 public:
  /// home: the start pose in the map frame (for a task with an unknown start, set when localized).
  TaskMachine(const TaskSpec& task, const TaskMachineOptions& o, const Pose2& home,
              std::vector<sim::Zone> zones);
  /// The map the planner plans on (the given map, or SLAM's).
  void set_map(const OccupancyGrid& map);
  /// Task 4: the exploration (run outside, on the map with the pallets painted in) has ended.
  void exploration_done(bool completed, const std::string& why);
  /// The map with the pallets seen painted in as obstacles (the lidar does not see them).
  OccupancyGrid painted_map(bool carrying) const;
  /// The map task 4's exploration plans on, the robot at `robot`: painted_map(false), each known
  /// pallet grown so that the robot's centre keeps the fork tips' reach from it (pallet_in_sweep's
  /// rule: the exploration turns in place where its paths begin and bend), except the cells
  /// within two planner radii + 0.05 m of a wall (a passage beside a pallet stays open), and a
  /// pallet the robot already stands within the reach of, or home.
  OccupancyGrid explore_map(const Pose2& robot) const;
  /// One camera frame's result with the odometry and map poses at the image's time.
  void observe(const forklift::FrameResult& frame, const Pose2& odom_at_image,
               const std::optional<Pose2>& pose_at_image, int64_t utime);
  MachineOutput step(const MachineInputs& in);

  MissionState state() const { return state_; }
  const TaskSpec& task() const { return task_; }
  /// Whether camera frames matter now (searching, exploring, approaching, picking): the others
  /// need not be rendered or detected.
  bool wants_frames() const;
  const std::string& failure() const { return failure_; }
  const std::vector<KnownPallet>& pallets() const { return known_; }
  const std::vector<Pose2>& plan() const { return plan_; }
  int waypoints_reached() const { return waypoint_; }
  int delivered() const { return delivered_; }
  const Pose2& home() const { return home_; }
  /// The task's zones in the map frame (the drop zone).
  const std::vector<sim::Zone>& zones() const { return zones_; }
  /// Decisions, in order, each with its time ("12.3 s: carry: to zone drop").
  const std::vector<std::string>& log() const { return log_; }
  /// Another part's decision in the log (the exploration's), with its time.
  void note(double t_s, const std::string& what);
  std::optional<forklift::PickState> pick_state() const;
  /// The fraction of the map's known-free cells the camera has looked at (camera_coverage.hpp).
  double looked_fraction() const { return map_ ? coverage_.looked_fraction(*map_) : 0.0; }
  /// A known pallet the fork tips would hit turning in place at `at` (its id): within
  /// pick.fork_tip_x (the tips from the axle) + 0.03 m of its footprint; nullopt: they clear all.
  std::optional<int> pallet_in_sweep(const Pose2& at) const;
  /// m from a pallet's footprint within which its fork tips would reach it turning in place
  double sweep_reach() const { return o_.pick.fork_tip_x + 0.03; }

 private:
  enum class Go { kGoing, kReached, kFailed };
  /// Plans to goal (once, then again when the path ends short of it), bounded by max_replans;
  /// short_m > 0 stops where the path comes within short_m of goal, facing it.
  Go go_to(const MachineInputs& in, MachineOutput& out, const Pose2& goal, bool carrying,
           bool heading, double short_m = 0);
  void reset_goal() { goal_active_ = false, attempts_ = 0; }
  void enter(MissionState s, const MachineInputs& in, const std::string& why);
  void fail(const MachineInputs& in, const std::string& why);
  void after_start(const MachineInputs& in);
  void step_explore(const MachineInputs& in);
  void step_localize(const MachineInputs& in, MachineOutput& out);
  void step_navigate(const MachineInputs& in, MachineOutput& out);
  void step_search(const MachineInputs& in, MachineOutput& out);
  void step_approach(const MachineInputs& in, MachineOutput& out);
  void step_pick(const MachineInputs& in, MachineOutput& out);
  void step_carry(const MachineInputs& in, MachineOutput& out);
  void step_place(const MachineInputs& in, MachineOutput& out);
  void step_backout(const MachineInputs& in, MachineOutput& out);
  void retry_pick(const MachineInputs& in, const std::string& why);
  bool check_lost(const MachineInputs& in);
  KnownPallet* target(const Pose2& from);
  OccupancyGrid painted_except(int id) const;  ///< every pallet seen but `id` painted in
  int expected_pallets() const;
  int spot_index() const;  ///< the spot the pallet being delivered goes on
  bool stacking() const;   ///< it goes on a pallet already there
  /// Viewpoints of the search region, or (no region) of a grid over the map, nearest first.
  std::vector<Pose2> search_viewpoints(const Pose2& from) const;
  /// Task 4: the viewpoint from which a full turn would look at the most places a pallet could
  /// still hide per metre to drive there (steps over the planner's free cells, plus
  /// search_spacing_m for the turn); none near one already in viewpoints_, nullopt: none left.
  std::optional<Pose2> next_viewpoint(const MachineInputs& in);
  std::vector<uint8_t> hiding_places(const OccupancyGrid& painted) const;
  std::optional<Pose2> staging_pose(const KnownPallet& p, const Pose2& from);

  TaskSpec task_;
  TaskMachineOptions o_;
  Pose2 home_;
  std::vector<sim::Zone> zones_;
  std::optional<OccupancyGrid> map_;
  MissionState state_ = MissionState::kLocalize, resume_ = MissionState::kNavigate;
  std::string failure_;
  std::vector<std::string> log_;
  std::vector<KnownPallet> known_;
  std::vector<Pose2> plan_;
  double state_t0_ = 0, turned_ = 0, last_theta_ = 0;
  double now_s_ = 0;  ///< the last step's time, for what observe() logs
  bool started_ = false;
  // go_to
  bool goal_active_ = false, path_sent_ = false;
  Pose2 goal_, reach_;  ///< the goal asked for; the end of the path sent
  int attempts_ = 0;
  std::string last_reason_;
  double next_try_t_ = 0;
  // navigate / search
  int waypoint_ = 0, viewpoint_ = -1, relocalizations_ = 0;
  bool looking_ = false;
  std::vector<Pose2> viewpoints_;  ///< task 4: those chosen so far (the last one current)
  bool exhaustive_ = false;        ///< task 4: every grid viewpoint (the coverage found nothing)
  CameraCoverage coverage_;
  // pallets
  int target_id_ = -1, pick_attempts_ = 0, delivered_ = 0;
  Pose2 approach_pallet_, staging_;  ///< the target's estimate the current approach was planned for
  std::unique_ptr<forklift::PickRoutine> pick_;
  std::optional<double> tare_n_;   ///< pick: the empty forks' load, read before the lift
  double carry_offset_x_ = 0.2;   ///< pallet centre ahead of the axle while carried
  std::vector<Pose2> sightings_;  ///< pick: the target's last map-frame sightings before insertion
  Pose2 backout_from_;
  bool fork_sent_ = false;
  std::optional<Pose2> place_end_;  ///< place: the pose the carry path ended at, crept onto
  double creep_m_ = 0;              ///< place: signed distance to creep along the heading
  Pose2 creep_from_;                ///< place: odometry where the creep started
  MissionState after_backout_ = MissionState::kDone;
  std::optional<Pose2> final_leg_;  ///< go_to appends this pose to the path it plans
  bool lifting_ = false;            ///< carry: raising to the stack height first
  bool explore_finished_ = false, explore_ok_ = false;
  std::string explore_why_;
};

}  // namespace mbot::mission
