// SLAM checkpoints (slam/checkpoint.hpp, SlamNode::resume_from): a restarted slam resumes from
// its map and pose, moved on by the odometry since; another run's checkpoint, or a bad file, is
// not used.
#include "slam/checkpoint.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "slam/slam_node.hpp"

namespace mbot::slam {
namespace {

LaserScan ring(int64_t utime) {
  LaserScan s;
  s.utime = utime;
  for (int i = 0; i < 90; ++i) {
    s.ranges.push_back(1.5f);
    s.thetas.push_back(static_cast<float>(i * 4 * kPi / 180));
  }
  return s;
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          (name + "_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed())))
      .string();
}

// A node that has mapped a ring of walls for 3 s, the robot at odometry (0.2, 0, 0).
SlamNode mapped_node() {
  SlamNode node(SlamOptions{}, std::nullopt);
  for (int k = 0; k <= 30; ++k) {
    const int64_t t = k * 100'000;
    node.on_odometry({t, {0.2 * k / 30.0, 0, 0}});
    node.on_scan(ring(t));
  }
  node.on_odometry({3'100'000, {0.2, 0, 0}});
  node.take_outputs();
  return node;
}

TEST(SlamCheckpoint, RoundTripsThroughAFileAndResumesMovedOnByTheOdometry) {
  SlamNode node = mapped_node();
  const SlamCheckpoint c = node.checkpoint();
  EXPECT_EQ(c.utime, 3'000'000);
  EXPECT_GT(c.processed, 0);
  const std::string path = temp_path("slam_checkpoint");
  write_checkpoint(c, path);
  const SlamCheckpoint r = read_checkpoint(path);
  EXPECT_EQ(r.map.cells, c.map.cells);
  EXPECT_EQ(r.frozen, c.frozen);
  EXPECT_NEAR(r.pose.x, c.pose.x, 1e-6);
  EXPECT_NEAR(r.odom.x, 0.2, 1e-9);
  EXPECT_EQ(r.processed, c.processed);
  EXPECT_GT(c.averages.slow, 0);  // augmented MCL's likelihood averages, to the last bit
  EXPECT_EQ(r.averages.slow, c.averages.slow);
  EXPECT_EQ(r.averages.fast, c.averages.fast);

  // a new process 5 s later; the robot drove 0.3 m more meanwhile (odometry 0.5). Its first
  // scan is carried by odometry (update_min_xy), so the pose shows the odometry since the save.
  SlamOptions later;
  later.update_min_xy = 1.0;
  later.update_min_theta = 1.0;
  SlamNode again(later, std::nullopt);
  again.resume_from(r);
  again.on_odometry({8'000'000, {0.5, 0, 0}});
  EXPECT_NE(again.take_note().find("resumed"), std::string::npos);
  EXPECT_TRUE(again.slam().started());
  EXPECT_EQ(again.slam().map().cells, c.map.cells);  // not an empty map
  // the filter judges injection against the history it had, not against its first scan here
  EXPECT_EQ(again.slam().filter().averages().slow, c.averages.slow);
  EXPECT_EQ(again.slam().filter().averages().fast, c.averages.fast);
  again.on_scan(ring(8'000'000));
  again.on_odometry({8'100'000, {0.5, 0, 0}});
  const auto out = again.take_outputs();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].update.pose.x, c.pose.x + 0.3, 1e-6);
  std::filesystem::remove(path);
}

TEST(SlamCheckpoint, ASlamRestartedInAnotherModeTakesTheCheckpointsMode) {
  // a task put slam in localization on its map; restarted, slam starts in its profile's full
  // mode and the checkpoint brings it back to localization on that map, at the saved pose
  SlamOptions loc;
  loc.mode = Mode::kLocalization;
  SlamNode localizing(loc, mapped_node().slam().map());
  for (int k = 0; k <= 10; ++k) {
    localizing.on_odometry({k * 100'000, {0, 0, 0}});
    localizing.on_scan(ring(k * 100'000));
  }
  localizing.on_odometry({1'100'000, {0, 0, 0}});
  const SlamCheckpoint c = localizing.checkpoint();
  ASSERT_EQ(c.mode, Mode::kLocalization);
  SlamNode restarted(SlamOptions{}, std::nullopt);
  ASSERT_EQ(restarted.mode(), Mode::kFull);
  restarted.resume_from(c);
  restarted.on_odometry({3'000'000, {0, 0, 0}});
  const std::string note = restarted.take_note();
  EXPECT_NE(note.find("resumed"), std::string::npos) << note;
  EXPECT_NE(note.find("in its localization mode"), std::string::npos) << note;
  EXPECT_EQ(restarted.mode(), Mode::kLocalization);
  EXPECT_TRUE(restarted.slam().started());
  EXPECT_EQ(restarted.slam().map().cells, c.map.cells);  // the given map, not an empty one
  restarted.on_scan(ring(3'000'000));
  restarted.on_odometry({3'100'000, {0, 0, 0}});
  const auto out = restarted.take_outputs();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_FALSE(restarted.status(out[0].update).global);  // from the pose, not from hypotheses
  EXPECT_NEAR(out[0].update.pose.x, c.pose.x, 0.05);
}

TEST(SlamCheckpoint, AnotherRunsCheckpointIsNotUsed) {
  const SlamCheckpoint c = mapped_node().checkpoint();
  SlamNode fresh(SlamOptions{}, std::nullopt);
  fresh.resume_from(c);
  fresh.on_odometry({1'000'000, {0, 0, 0}});  // the clock is before the checkpoint: a new run
  EXPECT_NE(fresh.take_note().find("another run"), std::string::npos);
  EXPECT_FALSE(fresh.slam().started());
  SlamNode old(SlamOptions{}, std::nullopt);
  old.resume_from(c, 120.0);
  old.on_odometry({200'000'000, {0, 0, 0}});  // 197 s later: too old to be this run's
  EXPECT_FALSE(old.slam().started());
  SlamOptions other;
  other.map_size_x = 20;  // another grid: refused, said so
  SlamNode wrong(other, std::nullopt);
  wrong.resume_from(c);
  wrong.on_odometry({4'000'000, {0, 0, 0}});
  EXPECT_NE(wrong.take_note().find("refused"), std::string::npos);
  EXPECT_FALSE(wrong.slam().started());
}

TEST(SlamCheckpoint, BadFilesAreRefusedWithTheReason) {
  const std::string path = temp_path("slam_checkpoint_bad");
  EXPECT_THROW(read_checkpoint(path + "_missing"), std::runtime_error);
  write_checkpoint(mapped_node().checkpoint(), path);
  std::string bytes;
  {
    std::ifstream f(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(f), {});
  }
  auto refused = [&](const std::string& content, const std::string& why) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << content;
    try {
      read_checkpoint(path);
      ADD_FAILURE() << "accepted: " << why;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  };
  refused(bytes.substr(0, bytes.size() - 10), "cut in the map");
  refused(bytes + "x", "bytes after the end");
  refused("hello\n", "not a SLAM checkpoint");
  std::string huge = bytes;
  huge.replace(huge.find("grid 200 200"), 12, "grid 2000000 2");
  refused(huge, "bad grid size");
  std::string nan = bytes;
  nan.replace(nan.find("pose "), 5, "pose nan ");
  refused(nan, "bad 'pose' line");
  std::string negative = bytes;
  negative.replace(negative.find("likelihood "), 11, "likelihood -");
  refused(negative, "bad 'likelihood' line");
  refused(bytes.substr(0, bytes.find("likelihood ")), "cut before 'likelihood'");
  // version 1 (no likelihood averages) is still read: the filter starts them afresh
  std::string v1 = bytes;
  v1.replace(v1.find("checkpoint 2"), 12, "checkpoint 1");
  const size_t at = v1.find("likelihood ");
  v1.erase(at, v1.find('\n', at) + 1 - at);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << v1;
  const SlamCheckpoint old = read_checkpoint(path);
  EXPECT_EQ(old.averages.slow, 0);
  EXPECT_EQ(old.map.cells.size(), 200u * 200u);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace mbot::slam
