// Offline replay pieces: beam-time respreading, the CARMEN source, scans waiting for odometry,
// mapping on ground truth, and the trajectory error against closed forms.
#include "slam/replay.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "slam/trajectory_error.hpp"

namespace mbot::slam {
namespace {

LaserScan scan_at(int64_t utime, int beams, int64_t beam_span) {
  LaserScan s;
  s.utime = utime;
  for (int i = 0; i < beams; ++i) {
    s.ranges.push_back(2.0f);
    s.thetas.push_back(static_cast<float>(2 * kPi * i / beams));
    s.times.push_back(utime + beam_span * i / std::max(1, beams - 1));
  }
  return s;
}

TEST(BeamTimer, AutoSpreadsOnlyScansWhoseBeamsShareOneStamp) {
  BeamTimer t(BeamTimes::kAuto);
  auto first = scan_at(1'000'000, 4, 0);
  t.apply(first);  // no period yet: as logged
  EXPECT_EQ(first.times.back(), 1'000'000);
  auto tiny = scan_at(1'200'000, 4, 100);  // 0.1 ms of a 200 ms period
  t.apply(tiny);
  EXPECT_EQ(tiny.times.front(), 1'000'000);  // spread over the period ending at utime
  EXPECT_EQ(tiny.times[2], 1'000'000 + 200'000 * 2 / 4);
  auto real = scan_at(1'400'000, 4, 150'000);  // already spread: kept
  t.apply(real);
  EXPECT_EQ(real.times.back(), 1'550'000);
}

TEST(BeamTimer, StartAndLogModes) {
  BeamTimer start(BeamTimes::kStart), log(BeamTimes::kLog);
  auto a = scan_at(1'000'000, 2, 0), b = scan_at(1'100'000, 2, 0);
  start.apply(a), start.apply(b);
  EXPECT_EQ(b.times[0], 1'100'000);
  EXPECT_EQ(b.times[1], 1'150'000);
  auto c = scan_at(1'000'000, 2, 0), d = scan_at(1'100'000, 2, 0);
  log.apply(c), log.apply(d);
  EXPECT_EQ(d.times[1], 1'100'000);
  EXPECT_THROW(parse_beam_times("sideways"), std::invalid_argument);
}

TEST(Replay, CarmenLogsGiveEachScanItsOdometryAndTheirOwnStamps) {
  CarmenLog c;
  for (int i = 0; i < 3; ++i) {
    CarmenScan s;
    s.timestamp = 100.5 + i;
    s.scan = scan_at(static_cast<int64_t>(s.timestamp * 1e6), 8, 0);
    s.scan.times.clear();
    s.odom = {0.1 * i, 0, 0};
    c.scans.push_back(s);
  }
  const auto log = from_carmen(c);
  ASSERT_EQ(log.events.size(), 6u);
  EXPECT_TRUE(std::holds_alternative<TimedPose>(log.events[0]));
  SlamOptions o;
  o.mode = Mode::kMapping;
  Slam slam(o);
  const auto r = replay(slam, log, BeamTimes::kAuto);
  ASSERT_EQ(r.lines.size(), 3u);
  EXPECT_EQ(r.lines[2].substr(0, 11), "102.500000 ");
  EXPECT_NEAR(r.trajectory[2].pose.x, 0.2, 1e-9);  // mapping without truth: odometry
}

TEST(Replay, ScansWaitForOdometryAndMappingUsesTheTruthAtTheirTime) {
  SensorLog log;
  log.events.emplace_back(TimedPose{0, {0, 0, 0}});
  log.events.emplace_back(scan_at(500'000, 8, 0));  // waits: odometry only reaches 0
  log.events.emplace_back(TimedPose{1'000'000, {1, 0, 0}});
  for (int64_t t = 0; t <= 1'000'000; t += 100'000) log.truth.push_back({t, {10 + t * 1e-6, 0, 0}});
  SlamOptions o;
  o.mode = Mode::kMapping;
  o.map_origin_x = 5;
  o.map_size_x = 10;
  Slam slam(o);
  const auto r = replay(slam, log, BeamTimes::kLog);
  ASSERT_EQ(r.trajectory.size(), 1u);
  EXPECT_NEAR(r.trajectory[0].pose.x, 10.5, 1e-9);
  EXPECT_EQ(r.lines[0].substr(0, 7), "500000 ");
}

TEST(TrajectoryError, ARigidlyMovedCopyHasNoErrorAndAnOffsetCopyItsOffset) {
  std::vector<TimedPose> truth, est, shifted;
  const Pose2 frame{3.0, -1.0, 0.7};  // the estimate's frame in the truth's
  for (int i = 0; i <= 100; ++i) {
    const double t = i * 0.1;
    const Pose2 p{std::cos(t), std::sin(2 * t), t};
    truth.push_back({i * 100'000, compose(frame, p)});
    est.push_back({i * 100'000, p});
    shifted.push_back({i * 100'000 - 50'000, p});  // the estimate's clock runs 50 ms behind
  }
  const auto e = trajectory_error(est, truth, 0);
  EXPECT_EQ(e.n, 101);
  EXPECT_LT(e.pos_rms_m, 1e-9);
  EXPECT_LT(e.heading_max_deg, 1e-6);
  EXPECT_LT(trajectory_error(shifted, truth, 50'000).pos_max_m, 1e-9);
  EXPECT_GT(trajectory_error(shifted, truth, 0).pos_rms_m, 1e-3);
}

TEST(TrajectoryError, AStandingRobotTakesTheRotationFromItsHeadings) {
  std::vector<TimedPose> truth, est;
  for (int i = 0; i < 10; ++i) {
    truth.push_back({i * 100'000, {1.0, 1.0, 0.5}});
    est.push_back({i * 100'000, {0.0, 0.0, 0.2}});
  }
  const auto e = trajectory_error(est, truth, 0);
  EXPECT_TRUE(e.rotation_from_headings);
  EXPECT_LT(e.heading_rms_deg, 1e-9);
}

TEST(ClosureTruth, AClosureIsFalseWhenItsRelativePoseIsNotTheTruesInAnyFrame) {
  // truth in another frame: the check compares relative poses only
  const Pose2 frame{2.0, 1.0, 0.3};
  std::vector<TimedPose> truth;
  std::vector<int64_t> times;
  PoseGraph g;
  const std::vector<Pose2> path{{0, 0, 0}, {1, 0, 0.5}, {1.5, 1, 1.5}, {0.1, 0.1, 3.0}};
  for (size_t i = 0; i < path.size(); ++i) {
    g.add_node(path[i]);
    times.push_back(static_cast<int64_t>(i) * 100'000);  // truth gaps up to 0.3 s are bridged
    truth.push_back({times.back(), compose(frame, path[i])});
  }
  GraphEdge right;
  right.from = 0, right.to = 3, right.relative = relative(path[0], path[3]), right.robust = true;
  GraphEdge wrong = right;
  wrong.from = 1, wrong.relative = compose(relative(path[1], path[3]), Pose2{0.3, 0, 0});
  GraphEdge sequential = wrong;  // not a closure: not checked
  sequential.robust = false;
  for (const auto& e : {right, wrong, sequential}) g.add_edge(e);
  const ClosureTruth c = check_closures(g, times, truth, 0);
  EXPECT_EQ(c.closures, 2);
  EXPECT_EQ(c.false_closures, 1);
  ASSERT_EQ(c.false_at.size(), 1u);
  EXPECT_EQ(c.false_at[0], 300'000);
  EXPECT_NEAR(c.max_err_m, 0.3, 1e-9);
  EXPECT_NEAR(c.mean_err_m, 0.15, 1e-9);
}

}  // namespace
}  // namespace mbot::slam
