#include "viewer/viewer_lcm.hpp"

#include <gtest/gtest.h>

#include <mbot_lcm_msgs/forklift_command_t.hpp>
#include <mbot_lcm_msgs/mbot_motor_command_t.hpp>
#include <mbot_lcm_msgs/mission_command_t.hpp>
#include <mbot_lcm_msgs/occupancy_grid_t.hpp>
#include <mbot_lcm_msgs/pallet_detections_t.hpp>
#include <mbot_lcm_msgs/slam_mode_t.hpp>
#include <mbot_lcm_msgs/slam_status_t.hpp>

#include "common/messages_lcm.hpp"

namespace mbot::viewer {
namespace {

template <class T>
std::vector<uint8_t> bytes(const T& m) {  // the message as it goes on the bus
  return encoded(m);
}
template <class T>
T decode(const std::vector<uint8_t>& b) {
  T m{};
  EXPECT_GE(m.decode(b.data(), 0, static_cast<int>(b.size())), 0);
  return m;
}

struct BridgeTest : ::testing::Test {
  ChannelNames names{{"SLAM_POSE=MY_POSE"}, viewer_channels()};
  ViewerOptions o;
  Bridge b{names, o};
  nlohmann::json only(const Shown& s) {
    EXPECT_EQ(s.keyed.size(), 1u);
    return s.keyed.empty() ? nlohmann::json() : nlohmann::json::parse(s.keyed[0].second);
  }
};

TEST_F(BridgeTest, ShowsPosesInTheSlamFrameWithTheirError) {
  mbot_lcm_msgs::slam_status_t st{};
  st.utime = 1000, st.mode = 2 /* full */, st.scans = 1, st.fit = 1;
  EXPECT_TRUE(b.on_message("SLAM_STATUS", bytes(st), 1).keyed.size() == 1);
  mbot_lcm_msgs::pose_xyt_t truth{1000, -4.0f, -4.0f, 0.0f};
  EXPECT_TRUE(b.on_message("TRUE_POSE", bytes(truth), 2).keyed.empty());  // frame not known yet
  mbot_lcm_msgs::pose_xyt_t slam{1000, 0.0f, 0.0f, 0.0f};
  EXPECT_TRUE(b.on_message("SLAM_POSE", bytes(slam), 3).keyed.empty()) << "renamed: MY_POSE";
  auto j = only(b.on_message("MY_POSE", bytes(slam), 3));
  EXPECT_EQ(j["channel"], "SLAM_POSE");
  EXPECT_DOUBLE_EQ(j["error_m"].get<double>(), 0.0);
  truth = {2000, -3.0f, -4.0f, 0.0f};
  j = only(b.on_message("TRUE_POSE", bytes(truth), 4));
  EXPECT_NEAR(j["x"].get<double>(), 1.0, 1e-6);  // 1 m from the start, in the start frame
  slam = {2000, 0.9f, 0.0f, 0.0f};
  EXPECT_NEAR(only(b.on_message("MY_POSE", bytes(slam), 5))["error_m"].get<double>(), 0.1, 1e-4);
  EXPECT_EQ(b.bus_utime(), 2000);
}

TEST_F(BridgeTest, CountsMessagesThatDoNotDecodeOrCannotBeUsed) {
  const std::vector<uint8_t> garbage = {1, 2, 3};
  EXPECT_TRUE(b.on_message("LIDAR", garbage, 1).keyed.empty());
  mbot_lcm_msgs::lidar_t l{};
  l.num_ranges = 1;
  l.ranges = {std::nanf("")}, l.thetas = {0.0f}, l.times = {0}, l.intensities = {0};
  const auto s = b.on_message("LIDAR", bytes(l), 2);  // a NaN beam is left out, not shown as 0
  ASSERT_EQ(s.keyed.size(), 1u);
  EXPECT_TRUE(nlohmann::json::parse(s.keyed[0].second)["ranges"].empty());
  mbot_lcm_msgs::pose_xyt_t bad{0, std::nanf(""), 0, 0};
  EXPECT_TRUE(b.on_message("MY_POSE", bytes(bad), 3).keyed.empty());
  EXPECT_EQ(b.bad_messages(), 2);
  const auto channels = b.monitor().snapshot(3);
  ASSERT_EQ(channels.size(), 2u);
  EXPECT_EQ(channels[0]["type"], "lidar_t");
  EXPECT_EQ(channels[0]["count"], 2);
  EXPECT_NE(channels[0]["type"], "") << "an unknown 3-byte message names no type";
}

TEST_F(BridgeTest, ShowsTheDetectorsTagsWithTheirCorners) {
  mbot_lcm_msgs::pallet_detections_t m{};
  m.utime = 42, m.num_tags = 1;
  mbot_lcm_msgs::pallet_tag_t t{};
  t.id = 7;
  for (int k = 0; k < 8; ++k) t.corners_px[k] = 10.0f * k;
  m.tags.push_back(t);
  auto j = only(b.on_message("PALLET_DETECTIONS", bytes(m), 1));
  EXPECT_EQ(j["utime"], 42);
  ASSERT_EQ(j["tags"].size(), 1u);
  EXPECT_EQ(j["tags"][0]["id"], 7);
  EXPECT_DOUBLE_EQ(j["tags"][0]["corners"][7].get<double>(), 70.0);
}

TEST(Bridge, EveryChannelItDecodesIsInItsListAndGarbageOnAnyIsCounted) {
  const ChannelNames names({}, viewer_channels());
  ViewerOptions o;
  Bridge b(names, o);
  const std::vector<uint8_t> garbage(40, 0xab);
  int n = 0;
  for (const char* ch : viewer_channels()) {
    EXPECT_NO_THROW(b.on_message(ch, garbage, ++n)) << ch;  // a name missing from the list throws
  }
  EXPECT_EQ(b.bad_messages(), n - 2) << "all but FORKLIFT_COMMAND and MISSION_COMMAND (only sent)";
}

TEST_F(BridgeTest, GivesTheMapAsAGrid) {
  mbot_lcm_msgs::occupancy_grid_t m{};
  m.utime = 7, m.meters_per_cell = 0.05f, m.width = 4, m.height = 3, m.num_cells = 12;
  m.cells.assign(12, -5);
  const auto s = b.on_message("SLAM_MAP", bytes(m), 1);
  ASSERT_TRUE(s.map);
  EXPECT_EQ(s.map->width, 4);
  EXPECT_EQ(s.map_utime, 7);
  m.num_cells = 11;  // does not match
  m.cells.resize(11);
  EXPECT_FALSE(b.on_message("SLAM_MAP", bytes(m), 2).map);
}

TEST_F(BridgeTest, TurnsThePagesActionsIntoMessages) {
  auto a = b.on_action(R"({"op": "goal", "x": 1.5, "y": -0.25})");
  ASSERT_TRUE(a.ack["ok"].get<bool>()) << a.ack.dump();
  EXPECT_EQ(a.channel, "PATH_REQUEST");
  const auto goal = decode<mbot_lcm_msgs::pose_xyt_t>(a.data);
  EXPECT_FLOAT_EQ(goal.x, 1.5f);
  EXPECT_FLOAT_EQ(goal.y, -0.25f);

  a = b.on_action(R"({"op": "set_pose", "x": 1, "y": 2, "theta": 0.5})");
  ASSERT_TRUE(a.ack["ok"].get<bool>());
  const auto mode = decode<mbot_lcm_msgs::slam_mode_t>(a.data);
  EXPECT_EQ(mode.mode, int{mbot_lcm_msgs::slam_mode_t::LOCALIZATION});
  EXPECT_EQ(mode.start, int{mbot_lcm_msgs::slam_mode_t::START_AT_POSE});
  EXPECT_FLOAT_EQ(mode.pose.theta, 0.5f);

  a = b.on_action(R"({"op": "slam_mode", "mode": "mapping"})");
  EXPECT_EQ(decode<mbot_lcm_msgs::slam_mode_t>(a.data).mode,
            int{mbot_lcm_msgs::slam_mode_t::MAPPING});
  EXPECT_EQ(decode<mbot_lcm_msgs::slam_mode_t>(a.data).start,
            int{mbot_lcm_msgs::slam_mode_t::START_KEEP});
  mbot_lcm_msgs::pose_xyt_t at{5, 1.25f, 0.5f, 0.1f};
  b.on_message("MY_POSE", bytes(at), 5);
  a = b.on_action(R"({"op": "slam_mode", "mode": "localization"})");  // from where SLAM is
  const auto loc = decode<mbot_lcm_msgs::slam_mode_t>(a.data);
  EXPECT_EQ(loc.start, int{mbot_lcm_msgs::slam_mode_t::START_AT_POSE});
  EXPECT_FLOAT_EQ(loc.pose.x, 1.25f);

  a = b.on_action(R"({"op": "drive", "v": 5, "w": -9})");  // limited
  const auto cmd = decode<mbot_lcm_msgs::mbot_motor_command_t>(a.data);
  EXPECT_FLOAT_EQ(cmd.trans_v, static_cast<float>(o.max_drive_v));
  EXPECT_FLOAT_EQ(cmd.angular_v, static_cast<float>(-o.max_drive_w));

  a = b.on_action(R"({"op": "mission", "command": "pause"})");
  EXPECT_EQ(a.channel, "MISSION_COMMAND");
  EXPECT_EQ(decode<mbot_lcm_msgs::mission_command_t>(a.data).command, "pause");
  EXPECT_FALSE(b.on_action(R"({"op": "mission", "command": "explode"})").ack["ok"].get<bool>());

  a = b.on_action(R"({"op": "forks", "name": "carry"})");
  EXPECT_EQ(decode<mbot_lcm_msgs::forklift_command_t>(a.data).name, "carry");

  for (const char* bad :
       {"not json", "[1]", R"({"op": "fly"})", R"({"op": "goal", "x": 1})",
        R"({"op": "goal", "x": "1", "y": 2})", R"({"op": "slam_mode", "mode": "dreaming"})"}) {
    a = b.on_action(bad);
    EXPECT_FALSE(a.ack["ok"].get<bool>()) << bad;
    EXPECT_TRUE(a.channel.empty()) << bad;
    EXPECT_FALSE(a.ack["text"].get<std::string>().empty()) << bad;
  }
}

}  // namespace
}  // namespace mbot::viewer
