#include "common/lcm_types_lcm.hpp"

#include <gtest/gtest.h>

#include <mbot_lcm_msgs/lidar_t.hpp>
#include <mbot_lcm_msgs/odometry_t.hpp>
#include <vector>

#include "common/bus_lcm.hpp"

namespace mbot {
namespace {

TEST(LcmTypes, NamesAMessageByItsFingerprint) {
  mbot_lcm_msgs::lidar_t scan{};
  scan.num_ranges = 1;
  scan.ranges = scan.thetas = scan.intensities = {1.0f};
  scan.times = {1};
  EXPECT_EQ(lcm_type_of(encoded(scan)), "lidar_t");
  // odometry_t has pose_xyt_t's fields: LCM gives both one fingerprint, and both are named
  const auto odo = lcm_type_of(encoded(mbot_lcm_msgs::odometry_t{}));
  EXPECT_TRUE(lcm_type_is(odo, "odometry_t")) << odo;
  EXPECT_TRUE(lcm_type_is(odo, "pose_xyt_t")) << odo;
  EXPECT_FALSE(lcm_type_is(odo, "lidar_t")) << odo;
  EXPECT_FALSE(lcm_type_is(odo, "pose")) << odo;
}

TEST(LcmTypes, UnknownAndShortMessagesAreSaidSo) {
  const std::vector<uint8_t> junk{1, 2, 3, 4, 5, 6, 7, 8, 9};
  EXPECT_EQ(lcm_type_of(junk), "an unknown type (fingerprint 0x0102030405060708)");
  EXPECT_EQ(lcm_type_of(std::vector<uint8_t>{1, 2}), "no message");
}

TEST(LcmTypes, ReadsAndShiftsTheUtimeOfAnyOfOurTypes) {
  mbot_lcm_msgs::lidar_t scan{};
  scan.utime = 1'234'567;
  scan.num_ranges = 1;
  scan.ranges = scan.thetas = scan.intensities = {1.0f};
  scan.times = {1'234'000};
  auto bytes = encoded(scan);
  EXPECT_EQ(lcm_utime_of(bytes), 1'234'567);
  ASSERT_TRUE(lcm_shift_utime(bytes, 200'000));
  EXPECT_EQ(lcm_utime_of(bytes), 1'434'567);
  mbot_lcm_msgs::lidar_t back{};
  ASSERT_GE(back.decode(bytes.data(), 0, static_cast<int>(bytes.size())), 0);
  EXPECT_EQ(back.times[0], 1'234'000);  // only the message's own stamp moves
  mbot_lcm_msgs::odometry_t odo{};
  odo.utime = 42;
  EXPECT_EQ(lcm_utime_of(encoded(odo)), 42);
  const std::vector<uint8_t> junk{1, 2, 3, 4, 5, 6, 7, 8, 9};
  EXPECT_FALSE(lcm_utime_of(junk));
  auto truncated = encoded(scan);
  truncated.resize(12);
  EXPECT_FALSE(lcm_utime_of(truncated));
  EXPECT_FALSE(lcm_shift_utime(truncated, 1));
  EXPECT_EQ(truncated.size(), 12u);
}

}  // namespace
}  // namespace mbot
