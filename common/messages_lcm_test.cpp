// The shared message conversions and their input checks (common/messages_lcm.hpp).
#include "common/messages_lcm.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mbot {
namespace {

mbot_lcm_msgs::lidar_t scan(int n) {
  mbot_lcm_msgs::lidar_t m{};
  m.utime = 1000;
  m.num_ranges = n;
  for (int i = 0; i < n; ++i) {
    m.ranges.push_back(1.0f + i);
    m.thetas.push_back(0.1f * i);
    m.times.push_back(1000 + 10 * i);
    m.intensities.push_back(47.0f);
  }
  return m;
}

TEST(Messages, ScanRoundTripKeepsEveryArray) {
  const LaserScan s = from_lcm(scan(5));
  EXPECT_EQ(s.utime, 1000);
  EXPECT_EQ(s.ranges.size(), 5u);
  EXPECT_EQ(s.times.back(), 1040);
  EXPECT_EQ(s.intensities.size(), 5u);
  const auto m = to_lcm(s);
  EXPECT_EQ(m.num_ranges, 5);
  EXPECT_EQ(m.thetas, scan(5).thetas);
}

TEST(Messages, InconsistentScansAreRefusedAndBackwardTimesDropped) {
  auto m = scan(4);
  m.num_ranges = 5;
  EXPECT_THROW(from_lcm(m), MessageError);
  m = scan(4);
  m.thetas.pop_back();
  EXPECT_THROW(from_lcm(m), MessageError);
  m = scan(4);
  m.times[2] = 0;  // goes backwards: the scan counts as instantaneous
  EXPECT_TRUE(from_lcm(m).times.empty());
}

TEST(Messages, NonFinitePosesAndPathsAreRefused) {
  mbot_lcm_msgs::pose_xyt_t p{};
  p.x = NAN;
  EXPECT_THROW(from_lcm(p), MessageError);
  const auto path = to_lcm(std::vector<Pose2>{{1, 2, 0.5}, {3, 4, -0.5}}, 77);
  EXPECT_EQ(path.path_length, 2);
  EXPECT_EQ(path.path[1].utime, 77);
  const auto back = from_lcm(path);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_FLOAT_EQ(static_cast<float>(back[1].y), 4.0f);
  auto bad = path;
  bad.path[0].theta = INFINITY;
  EXPECT_THROW(from_lcm(bad), MessageError);
  bad = path;
  bad.path_length = 3;
  EXPECT_THROW(from_lcm(bad), MessageError);
}

TEST(Messages, OdometryConvertsBothWays) {
  const auto m = to_lcm<mbot_lcm_msgs::odometry_t>({5, {1.5, -2.0, 0.25}});
  const auto p = from_lcm(m);
  EXPECT_EQ(p.utime, 5);
  EXPECT_DOUBLE_EQ(p.pose.theta, 0.25);
}

}  // namespace
}  // namespace mbot
