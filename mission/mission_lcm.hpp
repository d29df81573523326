// The mission process's messages: MISSION_STATUS out (one conversion), and the simulator's
// truth in (TRUE_POSE, TRUE_PALLETS, SIM_COLLISION) for the judge, when there is a simulator.
#pragma once

#include <cmath>
#include <mbot_lcm_msgs/mission_status_t.hpp>
#include <mbot_lcm_msgs/pallets_t.hpp>
#include <string>
#include <vector>

#include "common/bus_lcm.hpp"
#include "common/host_clock_lcm.hpp"
#include "mission/mission_node.hpp"
#include "mission/mission_report.hpp"
#include "slam/mode_ask.hpp"
#include "slam/slam_lcm.hpp"

namespace mbot::mission {

mbot_lcm_msgs::mission_status_t to_lcm(const MissionNode& n, const TaskSpec& task, int64_t utime);

/// What the simulator says happened, for the judge: the true path, the pallets, the contacts,
/// and how fast the robot stopped when its commands did (common/stop_latency.hpp).
class TruthRecord {
 public:
  explicit TruthRecord(const sim::World& world);
  /// TRUE_POSE, TRUE_PALLETS, SIM_COLLISION and the command streams watched for silences
  /// (MBOT_MOTOR_COMMAND, MBOT_WHEEL_PWM), names as given.
  void subscribe(Bus& bus, const std::string& pose, const std::string& pallets,
                 const std::string& collision, const std::vector<std::string>& commands);
  bool simulated() const { return have_pose_; }
  const Pose2& robot() const { return robot_; }
  const std::vector<Pose2>& path() const { return path_.points(); }
  const StopLatency& stops() const { return stops_; }
  /// The judge's inputs at time_s (the wall contacts said with the mission's state then).
  JudgeInputs judge_inputs(double time_s) const;
  /// A waypoint (world frame) reached now: the true error.
  void waypoint_reached(const Pose2& w) {
    wp_err_.push_back(std::hypot(robot_.x - w.x, robot_.y - w.y));
  }
  /// A wall contact, said with what the mission was doing.
  void note_state(const std::string& what) { doing_ = what; }

 private:
  void on_pallets(const mbot_lcm_msgs::pallets_t& m);
  bool have_pose_ = false;
  Pose2 robot_;
  ThinnedPath path_;
  std::vector<sim::PalletState> pallets_;
  int pushes_ = 0, drops_ = 0, collisions_ = 0;
  std::vector<double> wp_err_;
  std::vector<std::string> events_;
  std::string doing_;
  StopLatency stops_;
};

/// The mission node on the bus: its inputs subscribed; on each ODOMETRY (restamped on the host's
/// clock when the board's runs ahead of it, common/host_clock_lcm.hpp; the first also puts
/// SLAM in the task's mode, asked again until SLAM_STATUS shows it) one step,
/// MBOT_MOTOR_COMMAND, FORKLIFT_COMMAND, SLAM_MODE when localization restarts, MISSION_STATUS
/// when due, the waypoints reached told to the truth, and the lockstep acknowledgement.
class MissionLink {
 public:
  MissionLink(Bus& bus, const ChannelNames& name, const TaskSpec& task, MissionNode& node,
              TruthRecord& truth, const slam::ModeRequest& start, const std::string& lockstep);
  /// The robot stopped and the last MISSION_STATUS.
  void stop();

 private:
  void on_odometry(const TimedPose& board);
  void motor(const control::Command& c, int64_t utime);
  Bus& bus_;
  const ChannelNames& name_;
  const TaskSpec& task_;  ///< world frame (waypoints for the truth)
  MissionNode& node_;
  TruthRecord& truth_;
  slam::ModeRequest start_;
  slam::ModeAsk ask_;  ///< SLAM_MODE at the first tick, again until SLAM_STATUS shows the mode
  OdometryClock odometry_clock_;  ///< ODOMETRY on the host's clock (the frames' and the scans')
  std::string lockstep_;
  int reached_ = 0;
};

}  // namespace mbot::mission
