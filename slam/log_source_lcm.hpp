// Reads an LCM log (the course's channels, or overrides) into a SensorLog for replay: ODOMETRY
// and LIDAR in log order, TRUE_POSE, the log's own SLAM_POSE, and the robot -> TRUE_POSE clock
// offset (common/clock_align.hpp: median lags refined on yaw rate, from the gyro when the log
// has MBOT_IMU, in deg/s or rad/s as the data says, else from the odometry heading).
// What does not fit is said in SensorLog::warnings, with the fix where there is one: a channel
// missing or of another type (common/log_survey_lcm.hpp), no odometry (--odometry-from-encoders
// when the log has the course's encoders), lidar angles that turn the wrong way against the
// odometry (slam/scan_convention.hpp; --lidar-flip), a cut-off end.
#pragma once

#include <string>

#include "common/bus_lcm.hpp"
#include "mbot_firmware/core/odometry.hpp"
#include "slam/replay.hpp"

namespace mbot::slam {

struct LcmLogOptions {
  bool flip_lidar = false;              ///< negate every beam angle (the other convention)
  bool odometry_from_encoders = false;  ///< MBOT_ENCODERS (mbot_encoder_t) through wheel odometry
  fw::RobotGeometry geometry;           ///< for odometry_from_encoders
  double angle_sign = -1.0;             ///< SLAM's beam convention (SlamOptions::angle_sign)
};

/// name: the channels LIDAR, MBOT_ENCODERS, MBOT_IMU, ODOMETRY, SLAM_POSE, TRUE_POSE (with
/// overrides). Throws std::runtime_error when the file cannot be opened; undecodable ODOMETRY and
/// LIDAR messages are counted in bad_messages and skipped; a cut-off end is replayed up to the cut.
SensorLog read_lcm_log(const std::string& path, const ChannelNames& name,
                       const LcmLogOptions& o = {});

}  // namespace mbot::slam
