// Wire compatibility: every message on the course channels in the real BotLab logs must decode
// with our lcmtypes (LCM checks the 8-byte fingerprint of each message).
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <mbot_lcm_msgs/lidar_t.hpp>
#include <mbot_lcm_msgs/mbot_encoder_t.hpp>
#include <mbot_lcm_msgs/mbot_imu_t.hpp>
#include <mbot_lcm_msgs/mbot_motor_command_t.hpp>
#include <mbot_lcm_msgs/message_received_t.hpp>
#include <mbot_lcm_msgs/occupancy_grid_t.hpp>
#include <mbot_lcm_msgs/odometry_t.hpp>
#include <mbot_lcm_msgs/particles_t.hpp>
#include <mbot_lcm_msgs/pose_xyt_t.hpp>
#include <mbot_lcm_msgs/robot_path_t.hpp>
#include <mbot_lcm_msgs/timestamp_t.hpp>

#include "common/bus_lcm.hpp"

namespace mbot {
namespace {
using namespace mbot_lcm_msgs;

template <class T>
bool decodes(const LogEvent& ev) {
  return decode_as<T>(ev).has_value();
}

class LogDecodeTest : public ::testing::TestWithParam<std::string> {};

TEST_P(LogDecodeTest, EveryCourseChannelDecodesWithOurTypes) {
  const std::string path = std::string(MBOT_SHARED_DIR) + "/data/botlab/logs/" + GetParam();
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  // clang-format off
  const std::map<std::string, std::function<bool(const LogEvent&)>> checks = {
      {"LIDAR", decodes<lidar_t>}, {"ODOMETRY", decodes<odometry_t>},
      {"MBOT_ENCODERS", decodes<mbot_encoder_t>}, {"MBOT_IMU", decodes<mbot_imu_t>},
      {"MBOT_MOTOR_COMMAND", decodes<mbot_motor_command_t>}, {"TRUE_POSE", decodes<pose_xyt_t>},
      {"SLAM_POSE", decodes<pose_xyt_t>}, {"SLAM_MAP", decodes<occupancy_grid_t>},
      {"SLAM_PARTICLES", decodes<particles_t>}, {"MBOT_TIMESYNC", decodes<timestamp_t>},
      {"CONTROLLER_PATH", decodes<robot_path_t>}, {"PATH_RECIEVED", decodes<message_received_t>}};
  // clang-format on
  LogReader reader(path);
  std::map<std::string, int> ok, bad;
  while (auto ev = reader.next()) {
    auto it = checks.find(ev->channel);
    if (it == checks.end()) continue;
    (it->second(*ev) ? ok : bad)[ev->channel]++;
  }
  for (const char* ch : {"LIDAR", "ODOMETRY", "MBOT_ENCODERS", "MBOT_IMU", "MBOT_MOTOR_COMMAND",
                         "TRUE_POSE", "SLAM_POSE", "SLAM_MAP", "SLAM_PARTICLES"}) {
    EXPECT_GT(ok[ch], 0) << ch << " missing from " << path;
  }
  for (const auto& [ch, n] : bad)
    EXPECT_EQ(n, 0) << n << " messages on " << ch << " failed to decode";
  EXPECT_GT(ok["LIDAR"], 100);
  EXPECT_GT(ok["TRUE_POSE"], 2000);
}

TEST(LogDecode, WrongTypeIsRejectedByFingerprint) {
  LogReader reader(std::string(MBOT_SHARED_DIR) + "/data/botlab/logs/sweep_convex_10mx10m_5cm.log");
  while (auto ev = reader.next()) {
    if (ev->channel != "LIDAR") continue;
    EXPECT_FALSE(decode_as<odometry_t>(*ev).has_value());
    EXPECT_FALSE(decode_as<occupancy_grid_t>(*ev).has_value());
    auto scan = decode_as<lidar_t>(*ev);
    ASSERT_TRUE(scan.has_value());
    EXPECT_EQ(scan->num_ranges, static_cast<int>(scan->ranges.size()));
    return;
  }
  FAIL() << "no LIDAR message";
}

INSTANTIATE_TEST_SUITE_P(BotlabLogs, LogDecodeTest,
                         ::testing::Values("sweep_drive_square_10mx10m_5cm.log",
                                           "sweep_convex_10mx10m_5cm.log"));

}  // namespace
}  // namespace mbot
