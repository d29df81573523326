// One simulated MBot running the stack in-process: simulator, firmware core, SLAM and the
// controller's pose source, stepped one control tick at a time (lockstep, deterministic). The
// evaluations that need SLAM in the loop (eval slam, eval explore) share it.
#pragma once

#include <optional>

#include "mbot_firmware/core/firmware.hpp"
#include "motion_controller/path_follower.hpp"
#include "sim/simulator.hpp"
#include "slam/slam.hpp"

namespace mbot::tools {

class SlamRobot {
 public:
  SlamRobot(const sim::World& world, uint64_t seed, const slam::SlamOptions& options);
  /// Reads the sensors and runs the firmware for the tick starting now; odometry goes to SLAM
  /// and to the pose source.
  void sense();
  /// The pose the controller steers by (SLAM-corrected odometry); false when stale.
  bool pose(Pose2& out) const { return source_.pose(sim_.now_us(), out); }
  /// Applies the command, advances the physics one tick, and runs SLAM on a finished scan.
  std::optional<slam::SlamUpdate> act(const control::Command& c);
  int64_t now_us() const { return sim_.now_us(); }
  const sim::Simulator& sim() const { return sim_; }
  const slam::Slam& slam() const { return slam_; }

 private:
  sim::Simulator sim_;
  fw::Firmware fw_;
  slam::Slam slam_;
  control::PoseSource source_{0.5, 0.5};
  fw::FirmwareOutputs out_;
  static constexpr int64_t kTickUs = 10'000;  // 100 Hz, the firmware's control rate
};

}  // namespace mbot::tools
