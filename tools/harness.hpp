// In-process, lockstep composition of simulator + firmware core + path follower: the same library
// code the processes run, stepped deterministically in one thread (no bus), for evaluations and
// calibration that must be fast and repeat exactly for a seed.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "mbot_firmware/core/firmware.hpp"
#include "motion_controller/path_follower.hpp"
#include "sim/simulator.hpp"

namespace mbot::tools {

struct HarnessConfig {
  sim::SimConfig sim;
  fw::FirmwareConfig fw;
  control::FollowerOptions ctrl;
  double control_hz = 100.0;  ///< firmware tick and controller rate
  uint64_t seed = 1;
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

class Harness {
 public:
  Harness(sim::World world, const HarnessConfig& cfg);
  /// Advances one control tick with the given body command (bypassing the path follower).
  Sample tick_command(double v, double w);
  /// Follows the path (start frame) with the controller until done or timeout; returns samples.
  std::vector<Sample> follow(const std::vector<Pose2>& path, double timeout_s);
  sim::Simulator& simulator() { return sim_; }
  fw::Firmware& firmware() { return fw_; }
  double time_s() const { return static_cast<double>(sim_.now_us()) * 1e-6; }
  Pose2 true_in_start_frame() const;

 private:
  Sample tick(double v, double w);
  HarnessConfig cfg_;
  sim::Simulator sim_;
  fw::Firmware fw_;
  control::PathFollower follower_;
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

}  // namespace mbot::tools
