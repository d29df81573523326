// The LCM log source on the course's real drive_square log: every ODOMETRY and LIDAR in log
// order, the ground truth sorted, the clock offset the gyro gives, and a channel override.
#include "slam/log_source_lcm.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <mbot_lcm_msgs/lidar_t.hpp>

namespace mbot::slam {
namespace {

const std::string kLog =
    std::string(MBOT_SHARED_DIR) + "/data/botlab/logs/sweep_drive_square_10mx10m_5cm.log";
const ChannelNames kNames({}, {"LIDAR", "MBOT_ENCODERS", "MBOT_IMU", "ODOMETRY", "SLAM_POSE",
                               "TRUE_POSE"});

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
  EXPECT_TRUE(log.warnings.empty()) << log.warnings.front();
  // robot clock -> TRUE_POSE clock, from the gyro (deg/s in this log) against the mocap heading
  EXPECT_NEAR(log.clock_offset * 1e-6, 0.28, 0.02);
}

TEST(LogSource, AChannelOverrideReadsAnotherChannelAndAMissingFileIsAnError) {
  const ChannelNames renamed({"LIDAR=NO_SUCH_CHANNEL"}, {"LIDAR", "MBOT_ENCODERS", "MBOT_IMU",
                                                         "ODOMETRY", "SLAM_POSE", "TRUE_POSE"});
  const auto log = read_lcm_log(kLog, renamed);
  for (const auto& e : log.events) EXPECT_TRUE(std::holds_alternative<TimedPose>(e));
  EXPECT_THROW(read_lcm_log("/no/such.log", kNames), std::runtime_error);
}

bool said(const SensorLog& log, const std::string& what) {
  for (const auto& w : log.warnings)
    if (w.find(what) != std::string::npos) return true;
  return false;
}
std::string all(const SensorLog& log) {
  std::string s;
  for (const auto& w : log.warnings) s += w + "\n";
  return s;
}

/// The course log as an earlier course robot would have logged it: the lidar on RPLIDAR_LASER
/// with its angles the other way round, no ODOMETRY channel (the encoders and the rest as they
/// are).
std::string earlier_robot_log() {
  const auto path = (std::filesystem::temp_directory_path() / "mbot_earlier_robot.log").string();
  LogReader in(kLog);
  lcm::LogFile out(path, "w");
  while (auto ev = in.next()) {
    if (ev->channel == "ODOMETRY") continue;
    std::string chan = ev->channel;
    if (chan == "LIDAR") {
      mbot_lcm_msgs::lidar_t m{};
      m.decode(ev->data.data(), 0, static_cast<int>(ev->data.size()));
      for (auto& t : m.thetas) t = -t;
      ev->data.resize(static_cast<size_t>(m.getEncodedSize()));
      m.encode(ev->data.data(), 0, static_cast<int>(ev->data.size()));
      chan = "RPLIDAR_LASER";
    }
    lcm::LogEvent e{};
    e.timestamp = ev->timestamp;
    e.channel = chan;
    e.datalen = static_cast<int32_t>(ev->data.size());
    e.data = ev->data.data();
    out.writeEvent(&e);
  }
  return path;
}

LcmLogOptions options(bool flip, bool encoders) {
  LcmLogOptions o;
  o.flip_lidar = flip;
  o.odometry_from_encoders = encoders;
  return o;
}

TEST(LogSource, ALogThatDoesNotFitIsSaidSoWithTheFixesByName) {
  const auto path = earlier_robot_log();
  // as the user first tried: only the lidar channel renamed
  const ChannelNames renamed({"LIDAR=RPLIDAR_LASER"}, {"LIDAR", "MBOT_ENCODERS", "MBOT_IMU",
                                                       "ODOMETRY", "SLAM_POSE", "TRUE_POSE"});
  const auto first = read_lcm_log(path, renamed);
  EXPECT_TRUE(said(first, "no ODOMETRY messages")) << all(first);
  EXPECT_TRUE(said(first, "--odometry-from-encoders")) << all(first);
  // with odometry from the encoders, the mirrored lidar shows against the wheels' turns
  const auto second = read_lcm_log(path, renamed, options(false, true));
  EXPECT_TRUE(said(second, "look reversed")) << all(second);
  EXPECT_TRUE(said(second, "--lidar-flip")) << all(second);
  // both fixes: nothing left to say, and the log replays as the original one does
  const auto third = read_lcm_log(path, renamed, options(true, true));
  EXPECT_TRUE(third.warnings.empty()) << all(third);
  // without the rename: the lidar is found on its other channel and named
  const auto plain = read_lcm_log(path, kNames, options(false, true));
  EXPECT_TRUE(
      said(plain, "RPLIDAR_LASER carries lidar_t (replay it with --channel LIDAR=RPLIDAR_LASER)"))
      << all(plain);
  std::filesystem::remove(path);
}

TEST(LogSource, AFlipTheLogDidNotNeedIsSaidSo) {
  const auto log = read_lcm_log(kLog, kNames, options(true, false));
  EXPECT_TRUE(said(log, "look reversed")) << all(log);
  EXPECT_TRUE(said(log, "without --lidar-flip")) << all(log);
}

TEST(LogSource, AWrongTypeOnAChannelIsNamed) {
  const ChannelNames swapped({"ODOMETRY=MBOT_ENCODERS"}, {"LIDAR", "MBOT_ENCODERS", "MBOT_IMU",
                                                          "ODOMETRY", "SLAM_POSE", "TRUE_POSE"});
  const auto log = read_lcm_log(kLog, swapped);
  EXPECT_TRUE(said(log, "on MBOT_ENCODERS are mbot_encoder_t, not odometry_t")) << all(log);
}

TEST(LogSource, ACutOffLogReplaysWhatIsThereAndSaysTheEndWasCut) {
  const auto path = (std::filesystem::temp_directory_path() / "mbot_cut.log").string();
  {
    std::ifstream in(kLog, std::ios::binary);
    std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    bytes.resize(bytes.size() / 2);  // a copy interrupted half way
    std::ofstream(path, std::ios::binary)
        .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  const auto log = read_lcm_log(path, kNames);
  EXPECT_GT(log.events.size(), 500u);
  EXPECT_TRUE(said(log, "is cut off")) << all(log);
  EXPECT_TRUE(said(log, "replaying what came before it")) << all(log);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace mbot::slam
