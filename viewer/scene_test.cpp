#include "viewer/scene.hpp"

#include <gtest/gtest.h>

#include <string>

namespace mbot::viewer {
namespace {

std::string b64(const std::string& s) {
  return base64(reinterpret_cast<const uint8_t*>(s.data()), s.size());
}

TEST(Base64, MatchesRfc4648Vectors) {
  EXPECT_EQ(b64(""), "");
  EXPECT_EQ(b64("f"), "Zg==");
  EXPECT_EQ(b64("fo"), "Zm8=");
  EXPECT_EQ(b64("foo"), "Zm9v");
  EXPECT_EQ(b64("foob"), "Zm9vYg==");
  EXPECT_EQ(b64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(b64("foobar"), "Zm9vYmFy");
}

std::vector<uint8_t> unb64(const std::string& s) {
  static const std::string k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::vector<uint8_t> out;
  uint32_t acc = 0;
  int bits = 0;
  for (char c : s) {
    if (c == '=') break;
    acc = (acc << 6) | static_cast<uint32_t>(k.find(c));
    bits += 6;
    if (bits >= 8) bits -= 8, out.push_back(static_cast<uint8_t>((acc >> bits) & 0xff));
  }
  return out;
}

/// Applies a map message to cells as the page does.
void apply(const nlohmann::json& m, std::vector<int8_t>& cells) {
  if (m["full"].get<bool>())
    cells.assign(static_cast<size_t>(m["width"].get<int>() * m["height"].get<int>()), 0);
  for (const auto& run : m["runs"]) {
    const auto first = run[0].get<size_t>();
    const auto bytes = unb64(run[1].get<std::string>());
    for (size_t i = 0; i < bytes.size(); ++i) cells.at(first + i) = static_cast<int8_t>(bytes[i]);
  }
}

TEST(MapChanges, SendsTheWholeMapFirstThenOnlyWhatChanged) {
  OccupancyGrid g(200, 150, 0.05, -1.0, -0.75);
  for (size_t i = 0; i < g.cells.size(); ++i) g.cells[i] = static_cast<int8_t>(i % 7 - 3);
  MapChanges mc;
  std::vector<int8_t> page;
  const auto first = mc.update(g, 1);
  ASSERT_FALSE(first.is_null());
  EXPECT_TRUE(first["full"].get<bool>());
  EXPECT_EQ(first["width"], 200);
  EXPECT_DOUBLE_EQ(first["origin"][0].get<double>(), -1.0);
  apply(first, page);
  EXPECT_EQ(page, g.cells);
  EXPECT_TRUE(mc.update(g, 2).is_null());  // nothing changed: nothing sent

  g.at(3, 2) = 100, g.at(5, 2) = -100, g.at(130, 125) = 77;  // two close together, one far
  const auto change = mc.update(g, 3);
  ASSERT_FALSE(change.is_null());
  EXPECT_FALSE(change["full"].get<bool>());
  EXPECT_EQ(change["runs"].size(), 2u);
  EXPECT_LT(change.dump().size(), first.dump().size() / 20);
  apply(change, page);
  EXPECT_EQ(page, g.cells);

  EXPECT_EQ(mc.full(4)["runs"].size(), 1u);  // a page that opens now gets all of it
  OccupancyGrid bigger(250, 150, 0.05, -1.0, -0.75);
  EXPECT_TRUE(mc.update(bigger, 5)["full"].get<bool>());  // the map grew: sent whole
}

TEST(ChannelMonitor, CountsRatesAndMarksASilentChannel) {
  ChannelMonitor m;
  int64_t t = 1'000'000;
  for (int i = 0; i < 40; ++i, t += 50'000) m.on_message("LIDAR", "lidar_t", 100, t);
  m.on_message("PATH_REQUEST", "pose_xyt_t", 28, t);
  auto s = m.snapshot(t);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0]["name"], "LIDAR");
  EXPECT_NEAR(s[0]["rate_hz"].get<double>(), 20.0, 0.6);
  EXPECT_EQ(s[0]["count"], 40);
  EXPECT_EQ(s[0]["bytes"], 4000);
  EXPECT_FALSE(s[0]["silent"].get<bool>());
  s = m.snapshot(t + 1'500'000);  // 1.5 s later: both silent
  EXPECT_TRUE(s[0]["silent"].get<bool>());
  EXPECT_TRUE(s[1]["silent"].get<bool>());
  s = m.snapshot(t + 2'500'000);  // past the window: no rate left
  EXPECT_TRUE(s[0]["silent"].get<bool>());
  EXPECT_TRUE(s[1]["silent"].get<bool>());
  EXPECT_DOUBLE_EQ(s[0]["rate_hz"].get<double>(), 0.0);
}

TEST(TruthFrame, PutsTheTruthInTheFrameOfTheMapSlamUses) {
  TruthFrame f;
  EXPECT_TRUE(f.known());  // no SLAM_STATUS yet: the world's frame, but nothing measured
  EXPECT_FALSE(f.measured());
  f.on_status(TruthFrame::kFull, 1);
  EXPECT_FALSE(f.known());
  f.on_slam_pose({0, 0, 0}, Pose2{-4, -4, kPi / 2});  // SLAM starts at its origin
  ASSERT_TRUE(f.measured());
  Pose2 q = f.to_slam({-4, -3, kPi / 2});  // 1 m ahead of the start
  EXPECT_NEAR(q.x, 1.0, 1e-9);
  EXPECT_NEAR(q.y, 0.0, 1e-9);
  EXPECT_NEAR(q.theta, 0.0, 1e-9);
  f.on_status(TruthFrame::kFull, 5);
  f.on_request(false);
  f.on_status(TruthFrame::kLocalization, 1);  // in the map built so far: the frame stays
  EXPECT_NEAR(f.to_slam({-4, -3, kPi / 2}).x, 1.0, 1e-9);
  f.on_status(TruthFrame::kFull, 0);  // SLAM restarted: a new start frame
  EXPECT_FALSE(f.known());
  f.on_slam_pose({0, 0, 0}, Pose2{1, 2, 0});
  EXPECT_NEAR(f.to_slam({1, 2, 0}).x, 0.0, 1e-9);
  f.on_request(true);
  f.on_status(TruthFrame::kLocalization, 1);  // in a map file: the world's frame
  EXPECT_TRUE(f.measured());
  EXPECT_NEAR(f.to_slam({2, 3, 0}).x, 2.0, 1e-12);
  TruthFrame g;
  g.on_status(TruthFrame::kLocalization, 1);  // localizing from the start: a given map
  EXPECT_TRUE(g.measured());
  EXPECT_NEAR(g.to_slam({2, 3, 0}).y, 3.0, 1e-12);
}

TEST(TruthAligner, GivesTheTruePoseNearestInTime) {
  TruthAligner a;
  for (int i = 0; i < 100; ++i) a.add({i * 10'000, {i * 0.01, 0, 0}});
  ASSERT_TRUE(a.at(504'000));
  EXPECT_NEAR(a.at(504'000)->x, 0.50, 1e-12);
  EXPECT_FALSE(a.at(2'000'000));  // nothing within 0.05 s
}

TEST(PlaybackClock, PlaysPausesSeeksAndChangesSpeed) {
  PlaybackClock c(10'000'000, 20'000'000);
  EXPECT_EQ(c.advance(1.0), 11'000'000);
  c.set_speed(2.0);
  EXPECT_EQ(c.advance(1.0), 13'000'000);
  c.pause();
  EXPECT_EQ(c.advance(1.0), 13'000'000);
  EXPECT_TRUE(c.seek(12'000'000));   // backwards
  EXPECT_FALSE(c.seek(99'000'000));  // forwards, clamped to the end
  EXPECT_EQ(c.position(), 20'000'000);
  c.play();  // at the end: from the start
  EXPECT_EQ(c.position(), 10'000'000);
  EXPECT_TRUE(c.playing());
  c.set_speed(std::nan(""));
  EXPECT_DOUBLE_EQ(c.speed(), 2.0);
  EXPECT_NEAR(c.state()["duration_s"].get<double>(), 10.0, 1e-9);
}

}  // namespace
}  // namespace mbot::viewer
