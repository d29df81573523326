// The LCM log source on the course's real drive_square log: every ODOMETRY and LIDAR in log
// order, the ground truth sorted, the clock offset the gyro gives, and a channel override.
#include "slam/log_source_lcm.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace mbot::slam {
namespace {

const std::string kLog =
    std::string(MBOT_SHARED_DIR) + "/data/botlab/logs/sweep_drive_square_10mx10m_5cm.log";
const ChannelNames kNames({}, {"LIDAR", "MBOT_IMU", "ODOMETRY", "SLAM_POSE", "TRUE_POSE"});

TEST(LogSource, ReadsTheCourseLogWithItsClockOffset) {
  ASSERT_TRUE(std::filesystem::exists(kLog)) << kLog;
  const auto log = read_lcm_log(kLog, kNames);
  int scans = 0, odometry = 0;
  for (const auto& e : log.events) (std::holds_alternative<LaserScan>(e) ? scans : odometry)++;
  EXPECT_GT(scans, 100);  // ~5 Hz over 24.8 s
  EXPECT_GT(odometry, 1000);
  EXPECT_GT(log.truth.size(), 2000u);  // ~95 Hz motion capture
  for (size_t i = 1; i < log.truth.size(); ++i)
    ASSERT_LE(log.truth[i - 1].utime, log.truth[i].utime);
  EXPECT_FALSE(log.log_slam.empty());
  EXPECT_EQ(log.bad_messages, 0);
  // robot clock -> TRUE_POSE clock, from the gyro (deg/s in this log) against the mocap heading
  EXPECT_NEAR(log.clock_offset * 1e-6, 0.28, 0.02);
}

TEST(LogSource, AChannelOverrideReadsAnotherChannelAndAMissingFileIsAnError) {
  const ChannelNames renamed({"LIDAR=NO_SUCH_CHANNEL"},
                             {"LIDAR", "MBOT_IMU", "ODOMETRY", "SLAM_POSE", "TRUE_POSE"});
  const auto log = read_lcm_log(kLog, renamed);
  for (const auto& e : log.events) EXPECT_TRUE(std::holds_alternative<TimedPose>(e));
  EXPECT_THROW(read_lcm_log("/no/such.log", kNames), std::runtime_error);
}

}  // namespace
}  // namespace mbot::slam
