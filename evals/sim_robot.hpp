// One simulated MBot running the stack in-process: the simulator, the firmware core, the
// controller's pose source and (optionally) SLAM, stepped one control tick at a time in one
// thread (lockstep, no bus, deterministic for a seed). The same library code the processes run.
// Every evaluation and the calibration use it:
//   - tick_command(v, w): one tick with a body command straight to the firmware (square, step);
//   - follow(path): the path follower on the firmware's odometry (square);
//   - sense() / act(command): the SLAM loop (eval slam, eval explore): sense() reads the sensors
//     and runs the firmware, act() applies the command, runs SLAM on the scan the previous tick
//     finished (the odometry covers it now, as the slam process waits for) and advances the
//     physics; pose() is the SLAM-corrected odometry the controller steers by;
//   - simulator(): the bare simulator (the calibration's PWM sweep).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "mbot_firmware/core/firmware.hpp"
#include "motion_controller/path_follower.hpp"
#include "sim/simulator.hpp"
#include "slam/slam.hpp"

namespace mbot::evals {

struct SimRobotConfig {
  sim::SimConfig sim;
  fw::FirmwareConfig fw;  ///< sim_firmware_config() for the evaluations
  control::FollowerOptions ctrl;
  uint64_t seed = 1;
  std::optional<slam::SlamOptions> slam;  ///< SLAM in the loop (its seed is the robot's)
};

struct Sample {
  double t = 0;                       ///< s since start
  Pose2 truth;                        ///< true pose in the start frame
  Pose2 encoder, fused;               ///< odometry (start frame)
  double v_cmd = 0, w_cmd = 0;        ///< controller output
  double v_true = 0, w_true = 0;      ///< true body velocity from the wheel speeds (no slip)
  double v_ground = 0, w_ground = 0;  ///< true motion over the ground (slip, scrub)
  double pwm[2] = {0, 0};
};

class SimRobot {
 public:
  SimRobot(sim::World world, const SimRobotConfig& cfg);
  /// Advances one control tick with the given body command (bypassing the path follower).
  Sample tick_command(double v, double w);
  /// Follows the path (start frame) with the controller until done or timeout; returns samples.
  std::vector<Sample> follow(const std::vector<Pose2>& path, double timeout_s);

  /// SLAM loop: reads the sensors and runs the firmware for the tick starting now; odometry goes
  /// to SLAM and to the pose source.
  void sense();
  /// SLAM loop: the pose the controller steers by (SLAM-corrected odometry); false when stale.
  bool pose(Pose2& out) const { return source_.pose(sim_.now_us(), out); }
  /// SLAM loop: applies the command, runs SLAM on the scan the previous tick finished, advances
  /// the physics one tick.
  std::optional<slam::SlamUpdate> act(const control::Command& c);
  /// SLAM loop: a path follower's command with its speed capped by the lidar guard, as the
  /// controller process does (the scans and odometry so far).
  control::Command guarded(control::Command c) const {
    c.v = guard_.cap_v(c.v);
    return c;
  }

  sim::Simulator& simulator() { return sim_; }
  const sim::Simulator& sim() const { return sim_; }
  fw::Firmware& firmware() { return fw_; }
  const slam::Slam& slam() const { return *slam_; }
  slam::Slam& slam_mut() { return *slam_; }  ///< localization: set_map before the first tick
  int64_t now_us() const { return sim_.now_us(); }
  double time_s() const { return static_cast<double>(sim_.now_us()) * 1e-6; }
  Pose2 true_in_start_frame() const;

 private:
  fw::FirmwareInputs inputs();
  Sample tick(double v, double w);
  slam::SlamUpdate process_pending();
  SimRobotConfig cfg_;
  sim::Simulator sim_;
  fw::Firmware fw_;
  control::PathFollower follower_;
  std::unique_ptr<slam::Slam> slam_;
  control::PoseSource source_;
  control::ScanGuard guard_;
  std::optional<LaserScan> pending_;  ///< a finished scan the odometry does not cover yet
  fw::FirmwareOutputs out_;
  Pose2 start_;
  int64_t tick_us_;
};

struct OdomErrors {
  double final_pos_err_m = 0, mean_pos_err_m = 0, mean_heading_err_deg = 0;
};
OdomErrors odometry_errors(const std::vector<Sample>& s, bool fused);

/// Step response metrics on a signal sampled at fixed times.
struct StepMetrics {
  double rise_s = 0, overshoot_pct = 0, settle_1pct_s = 0;
};
/// t0: time of the step; target: commanded value. rise = 10%..90%; settle = last exit of the
/// +-1% band (of |target|).
StepMetrics step_metrics(const std::vector<double>& t, const std::vector<double>& y, double t0,
                         double target);

}  // namespace mbot::evals
