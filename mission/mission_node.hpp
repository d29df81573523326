// The mission process's logic without the bus: the task's state machine (task_machine.hpp) over
// what the other processes publish: SLAM's pose and health, its map (tasks 3, 4), the pallet
// detector's frames and the forklift's status. It follows the machine's paths itself (the path
// follower of the motion controller) and, for tasks 3 and 4, runs the exploration on the map
// with the pallets seen painted in: one MBOT_MOTOR_COMMAND per ODOMETRY, as the controller sends.
//
// Deterministic in lockstep: everything steps on ODOMETRY; a camera frame is applied at the first
// ODOMETRY after the tick it was taken in (whichever of the two messages came first), a map at
// the next ODOMETRY.
#pragma once

#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "common/odometry_continuity.hpp"
#include "common/trajectory.hpp"
#include "forklift/forklift.hpp"
#include "mission/task_machine.hpp"
#include "motion_controller/path_follower.hpp"
#include "planning/exploration.hpp"

namespace mbot::mission {

struct MissionNodeOptions {
  TaskMachineOptions machine;
  control::FollowerOptions follower;
  planning::ExplorationOptions exploration;  ///< tasks 3 and 4
  double status_period_s = 0.5;              ///< MISSION_STATUS at least this often
  bool wait_for_start = false;  ///< paused until MISSION_COMMAND "resume" (a person starts it)
};

/// SLAM's health with a processed scan (SLAM_STATUS).
struct SlamHealth {
  int64_t utime = 0;
  bool localizing = false;  ///< localization mode (else full SLAM or mapping)
  int64_t scans = 0;
  double spread_m = 0, fit = 0;
};

/// What the process publishes after one ODOMETRY.
struct MissionCommands {
  control::Command motor;                          ///< MBOT_MOTOR_COMMAND
  std::optional<forklift::ForkliftCommand> forks;  ///< FORKLIFT_COMMAND
  bool restart_localization = false;  ///< SLAM_MODE: localization again, hypotheses everywhere
  bool new_plan = false;              ///< the path followed changed
  bool status = false;                ///< MISSION_STATUS is due (state changed, or the period)
};

class MissionNode {
 public:
  /// task: in the robot's frame (task_in_frame), zones likewise; home: the start in that frame.
  /// given: the map for tasks 1 and 2 (nullopt for tasks 3 and 4, which map).
  MissionNode(const TaskSpec& task, std::vector<sim::Zone> zones, const Pose2& home,
              const MissionNodeOptions& o, std::optional<OccupancyGrid> given);

  void on_slam_pose(const TimedPose& p);
  void on_slam_health(const SlamHealth& h);
  void on_map(OccupancyGrid map);  ///< SLAM_MAP (tasks 3, 4)
  void on_frame(forklift::FrameResult frame, int64_t utime);
  void on_forks(const forklift::ForkliftStatus& s) { forks_ = s; }
  /// One step: the machine, the exploration (tasks 3, 4) and the follower at this odometry (the
  /// board's: a restarted board's, starting again at zero, is continued from the last pose).
  MissionCommands on_odometry(int64_t utime, const Pose2& odom);
  /// Times the board's odometry started again from zero (restarted firmware, a reset board).
  int odometry_restarts() const { return odometry_.restarts(); }

  /// MISSION_COMMAND: paused, the robot stands still and the machine waits (its time limit keeps
  /// running); resumed, it goes on from where it was.
  void set_paused(bool paused);
  bool paused() const { return paused_; }
  const TaskMachine& machine() const { return machine_; }
  bool finished() const;
  double time_s() const { return now_ * 1e-6; }
  /// Every path followed (the machine's and the exploration's), in the robot's frame.
  const std::vector<std::vector<Pose2>>& plans() const { return plans_; }
  const std::vector<Pose2>& plan() const { return plan_; }
  /// The robot's latest pose in the map (nullopt before SLAM gave one).
  std::optional<Pose2> map_pose() const {
    return map_hist_.empty() ? std::nullopt : std::optional(map_hist_.back().pose);
  }
  /// The latest SLAM map (task 4; empty before the first).
  const OccupancyGrid& slam_map() const { return slam_map_; }

 private:
  void apply_frames();
  void explore_step(const MachineInputs& in);
  /// A new path to follow, kept for the picture (the last kKeptPlans: a patrol plans for hours).
  void new_plan(const std::vector<Pose2>& path);

  TaskSpec task_;
  MissionNodeOptions o_;
  TaskMachine machine_;
  planning::Exploration explore_;
  control::PathFollower follower_;
  control::PoseSource source_;
  OdometryContinuity odometry_;  // one odometry frame across a restarted board (the pick's)
  bool explores_;
  std::optional<SlamHealth> health_;
  std::optional<TimedPose> held_pose_;  ///< the latest pose from before health_
  bool slam_seen_ = false;              ///< a pose from SLAM in the mission's mode
  forklift::ForkliftStatus forks_;
  std::vector<TimedPose> odom_hist_, map_hist_;
  std::deque<std::pair<int64_t, forklift::FrameResult>> frames_;
  std::optional<OccupancyGrid> new_map_;
  OccupancyGrid slam_map_;
  static constexpr size_t kKeptPlans = 500;
  std::vector<std::vector<Pose2>> plans_;  ///< the last kKeptPlans
  std::vector<Pose2> plan_;
  bool planned_ = false;  ///< a new plan in this step
  int64_t now_ = 0, prev_odom_ = -1, last_status_ = -1'000'000'000;
  int64_t last_step_utime_ = -1;  // the last ODOMETRY stepped on, and its motor command:
  control::Command last_motor_;   // a repeat of it gets the same
  double next_explore_ = 1.0;
  MissionState last_state_ = MissionState::kFailed;
  bool paused_ = false, status_now_ = false;
};

}  // namespace mbot::mission
