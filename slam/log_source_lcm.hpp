// Reads an LCM log (the course's channels, or overrides) into a SensorLog for replay: ODOMETRY
// and LIDAR in log order, TRUE_POSE, the log's own SLAM_POSE, and the robot -> TRUE_POSE clock
// offset (common/clock_align.hpp: median lags refined on yaw rate, from the gyro when the log
// has MBOT_IMU, in deg/s or rad/s as the data says, else from the odometry heading).
#pragma once

#include <string>

#include "common/bus_lcm.hpp"
#include "slam/replay.hpp"

namespace mbot::slam {

/// name: the channels LIDAR, MBOT_IMU, ODOMETRY, SLAM_POSE, TRUE_POSE (with overrides).
/// Throws std::runtime_error when the file cannot be opened; undecodable ODOMETRY and LIDAR
/// messages are counted in bad_messages and skipped, as are truncated or corrupt log tails.
SensorLog read_lcm_log(const std::string& path, const ChannelNames& name);

}  // namespace mbot::slam
