// A real log's odometry inputs and ground truth (MBOT_ENCODERS, MBOT_IMU, TRUE_POSE, ODOMETRY),
// and their replay through the firmware's odometry core. Shared by `eval odometry` (geometry
// fitted from the log) and `eval drift` (the firmware's nominal geometry, as on a robot nobody
// calibrated, beside the simulator on the same route).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/clock_align.hpp"
#include "common/geometry.hpp"
#include "evals/odometry_fit.hpp"
#include "mbot_firmware/core/odometry.hpp"

namespace mbot::evals {

constexpr int64_t kGap = 200'000;  ///< the longest ground-truth gap interpolated over (us)

struct OdometryLog {
  std::vector<EncoderSample> enc;
  std::vector<HeadingSample> gyro;  ///< z rate as logged
  std::vector<TimedPose> truth, odometry;
  ClockSamples clocks;
  int bad = 0;
};

/// Reads the channels; throws std::runtime_error naming the file when encoders or truth are
/// missing. Undecodable messages are counted in `bad`.
OdometryLog read_odometry_log(const std::string& path);

struct Row {
  double t = 0;  ///< s since the first encoder message
  Pose2 truth, encoder, fused, logged;
  bool have_logged = false;
};

/// Replays the encoders (and the latest gyro rate per tick, times gscale) through the firmware
/// odometry with geometry g; poses relative to the start, truth at encoder time + off.
std::vector<Row> replay_odometry(const OdometryLog& l, const fw::RobotGeometry& g, double gscale,
                                 int64_t off, const fw::OdometryOptions& oo);

/// The fitted geometry as the firmware's (ticks_per_rev 1000, radii from metres per tick).
fw::RobotGeometry fitted_geometry(const OdometryGeometry& geo);

}  // namespace mbot::evals
