// The integrity trailer on the bus (Bus::publish seals, Bus::subscribe and decode_as check),
// over LCM's in-process provider.
#include <gtest/gtest.h>

#include <mbot_lcm_msgs/pose_xyt_t.hpp>

#include "common/bus_lcm.hpp"
#include "common/lcm_types_lcm.hpp"

namespace mbot {
namespace {

mbot_lcm_msgs::pose_xyt_t pose() {
  mbot_lcm_msgs::pose_xyt_t m{};
  m.utime = 123456, m.x = 1.5f, m.y = -2.0f, m.theta = 0.25f;
  return m;
}

struct Received {
  std::vector<mbot_lcm_msgs::pose_xyt_t> poses;
};

void drain(Bus& bus) {
  while (bus.raw().handleTimeout(0) > 0) {
  }
}

TEST(BusSeal, PublishedMessagesCarryTheTrailerAndArriveIntact) {
  Bus bus("memq://");
  Received r;
  bus.subscribe<mbot_lcm_msgs::pose_xyt_t>("P", [&](const auto& m) { r.poses.push_back(m); });
  bus.subscribe_raw("P", [&](const std::string&, const uint8_t* d, size_t n) {
    EXPECT_EQ(check_seal(std::span(d, n), encoded(pose()).size()), SealCheck::kIntact);
  });
  bus.publish("P", pose());
  drain(bus);
  ASSERT_EQ(r.poses.size(), 1u);
  EXPECT_EQ(r.poses[0].x, 1.5f);
  EXPECT_EQ(bus.bad_messages(), 0);
}

TEST(BusSeal, AChangedByteThatStillDecodesIsDroppedAndCounted) {
  Bus bus("memq://");
  Received r;
  bus.subscribe<mbot_lcm_msgs::pose_xyt_t>("P", [&](const auto& m) { r.poses.push_back(m); });
  auto bytes = sealed(pose());
  bytes[12] ^= 0x40;  // inside utime: still a pose_xyt_t, with another time
  mbot_lcm_msgs::pose_xyt_t check{};
  ASSERT_GE(check.decode(bytes.data(), 0, static_cast<int>(bytes.size())), 0);
  bus.publish_raw("P", bytes);
  drain(bus);
  EXPECT_TRUE(r.poses.empty());
  EXPECT_EQ(bus.bad_messages(), 1);
}

TEST(BusSeal, MessagesWithoutTheTrailerAreTakenAsBefore) {
  Bus bus("memq://");
  Received r;
  bus.subscribe<mbot_lcm_msgs::pose_xyt_t>("P", [&](const auto& m) { r.poses.push_back(m); });
  bus.publish_raw("P", encoded(pose()));  // the course's logs, the MBot's bridge, a browser
  drain(bus);
  ASSERT_EQ(r.poses.size(), 1u);
  EXPECT_EQ(bus.bad_messages(), 0);
}

TEST(BusSeal, LogEventsAreCheckedToo) {
  LogEvent ev{0, "P", sealed(pose())};
  EXPECT_TRUE(decode_as<mbot_lcm_msgs::pose_xyt_t>(ev).has_value());
  ev.data[20] ^= 1;
  EXPECT_FALSE(decode_as<mbot_lcm_msgs::pose_xyt_t>(ev).has_value());
  ev.data = encoded(pose());
  EXPECT_TRUE(decode_as<mbot_lcm_msgs::pose_xyt_t>(ev).has_value());
}

TEST(BusSeal, ARestampedMessageKeepsItsTrailerValid) {
  auto bytes = sealed(pose());
  ASSERT_TRUE(lcm_shift_utime(bytes, 200'000));
  EXPECT_EQ(lcm_utime_of(bytes), 323456);
  EXPECT_EQ(check_seal(bytes, encoded(pose()).size()), SealCheck::kIntact);
  auto plain = encoded(pose());
  ASSERT_TRUE(lcm_shift_utime(plain, 1));
  EXPECT_EQ(check_seal(plain, plain.size()), SealCheck::kUnsealed);
}

}  // namespace
}  // namespace mbot
