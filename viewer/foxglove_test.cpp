#include "viewer/foxglove.hpp"

#include <gtest/gtest.h>

namespace mbot::viewer {
namespace {

TEST(Foxglove, AdvertisesEachTopicOnceAndFramesMessagesPerSubscription) {
  FoxgloveSession f;
  const auto info = nlohmann::json::parse(f.server_info("test"));
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["supportedEncodings"][0], "json");
  EXPECT_EQ(f.advertise_all(), "");
  const auto [id, ad] = f.channel("SLAM_POSE", "mbot_lcm_msgs.pose_xyt_t", R"({"type":"object"})");
  ASSERT_TRUE(ad);
  const auto a = nlohmann::json::parse(*ad);
  EXPECT_EQ(a["op"], "advertise");
  EXPECT_EQ(a["channels"][0]["topic"], "SLAM_POSE");
  EXPECT_EQ(a["channels"][0]["encoding"], "json");
  EXPECT_EQ(a["channels"][0]["schemaEncoding"], "jsonschema");
  EXPECT_FALSE(f.channel("SLAM_POSE", "", "").second);  // once
  EXPECT_EQ(f.channel("SLAM_POSE", "", "").first, id);
  EXPECT_FALSE(f.subscribed(id));
  EXPECT_EQ(f.on_client_text(7, R"({"op":"subscribe","subscriptions":[{"id":3,"channelId":)" +
                                    std::to_string(id) + "}]}"),
            "");
  EXPECT_TRUE(f.subscribed(id));
  const auto frames = f.frames(id, 0x0102030405060708ull, R"({"x":1})");
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].client, 7);
  const std::string& b = frames[0].bytes;
  ASSERT_EQ(b.size(), 13u + 7u);
  EXPECT_EQ(b[0], 0x01);
  EXPECT_EQ(b[1], 3);     // subscription id, little-endian
  EXPECT_EQ(b[5], 0x08);  // timestamp, little-endian
  EXPECT_EQ(b[12], 0x01);
  EXPECT_EQ(b.substr(13), R"({"x":1})");
  EXPECT_EQ(f.on_client_text(7, R"({"op":"unsubscribe","subscriptionIds":[3]})"), "");
  EXPECT_FALSE(f.subscribed(id));
  f.on_client_text(
      8, R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":)" + std::to_string(id) + "}]}");
  f.on_client_closed(8);
  EXPECT_FALSE(f.subscribed(id));
}

TEST(Foxglove, AnswersBadRequestsWithAStatusNotACrash) {
  FoxgloveSession f;
  for (const char* bad : {"garbage", "[]", R"({"op":"advertise","channels":[]})",
                          R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":99}]})",
                          R"({"op":"subscribe","subscriptions":[{"id":"x","channelId":1}]})"}) {
    const auto reply = f.on_client_text(1, bad);
    ASSERT_FALSE(reply.empty()) << bad;
    EXPECT_EQ(nlohmann::json::parse(reply)["op"], "status") << bad;
  }
}

}  // namespace
}  // namespace mbot::viewer
