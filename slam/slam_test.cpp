// SLAM library: small synthetic scenes with closed-form expectations.
#include "slam/slam.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "slam/carmen.hpp"
#include "slam/test_scenes.hpp"

namespace mbot::slam {
namespace {

TEST(Mapping, OneRayIntoASixBySixGrid) {
  OccupancyGrid g(6, 6, 1.0, 0.0, 0.0, 0);
  MapperOptions o;
  o.hit = 5, o.miss = 1, o.max_range = 10.0;
  Mapper m(o);
  // From the center of cell (0, 2) along +x, 4 m: cells (0..3, 2) free, (4, 2) hit.
  m.update(g, Pose2{0.5, 2.5, 0.0}, {{0, 0, 4.0f, 0, true}});
  for (int x = 0; x < 4; ++x) EXPECT_EQ(g.at(x, 2), -1) << x;
  EXPECT_EQ(g.at(4, 2), 5);
  EXPECT_EQ(g.at(5, 2), 0);
  int touched = 0;
  for (auto c : g.cells) touched += c != 0;
  EXPECT_EQ(touched, 5);
}

TEST(Mapping, FrozenCellsAreLeftAlone) {
  OccupancyGrid g(6, 6, 1.0, 0.0, 0.0, 0);
  MapperOptions o;
  o.hit = 5, o.miss = 1, o.max_range = 10.0;
  Mapper m(o);
  std::vector<uint8_t> frozen(g.cells.size(), 0);
  frozen[2 * 6 + 1] = 1;  // cell (1, 2) on the ray
  frozen[2 * 6 + 4] = 1;  // the end cell (4, 2)
  m.update(g, Pose2{0.5, 2.5, 0.0}, {{0, 0, 4.0f, 0, true}}, &frozen);
  EXPECT_EQ(g.at(0, 2), -1);
  EXPECT_EQ(g.at(1, 2), 0);
  EXPECT_EQ(g.at(2, 2), -1);
  EXPECT_EQ(g.at(4, 2), 0);
  std::vector<uint8_t> wrong_size(3, 1);  // a mask of the wrong size is ignored
  m.update(g, Pose2{0.5, 2.5, 0.0}, {{0, 0, 4.0f, 0, true}}, &wrong_size);
  EXPECT_EQ(g.at(4, 2), 5);
}

TEST(Mapping, RaysBeyondMaxRangeOnlyClearUpToIt) {
  OccupancyGrid g(6, 6, 1.0, 0.0, 0.0, 0);
  MapperOptions o;
  o.max_range = 3.0;
  Mapper m(o);
  m.update(g, Pose2{0.5, 0.5, 0.0}, {{0, 0, 3.0f, 0, false}});  // a no-return beam cut at max range
  for (int x = 0; x <= 3; ++x) EXPECT_LT(g.at(x, 0), 0) << x;
  EXPECT_EQ(g.at(4, 0), 0);
}

TEST(Mapping, AHitBeyondMaxRangeClearsUpToItAndMarksNothing) {
  OccupancyGrid g(8, 1, 1.0, 0.0, 0.0, 0);
  MapperOptions o;
  o.max_range = 3.0;
  Mapper m(o);
  // A wall 5 m away, scored by the matcher (score_range) but beyond the mapper's range.
  m.update(g, Pose2{0.5, 0.5, 0.0}, {{0, 0, 5.0f, 0, true}});
  for (int x = 0; x <= 3; ++x) EXPECT_LT(g.at(x, 0), 0) << x;
  for (int x = 4; x < 8; ++x) EXPECT_EQ(g.at(x, 0), 0) << x;
}

TEST(Mapping, LogOddsSaturate) {
  OccupancyGrid g(3, 1, 1.0, 0.0, 0.0, 0);
  Mapper m;
  for (int i = 0; i < 100; ++i) m.update(g, Pose2{0.5, 0.5, 0.0}, {{0, 0, 2.0f, 0, true}});
  EXPECT_EQ(g.at(2, 0), 127);
  EXPECT_EQ(g.at(0, 0), -127);
}

TEST(Bresenham, DiagonalAndSteepLines) {
  std::vector<std::pair<int, int>> c;
  bresenham(0, 0, 3, 3, c);
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c[2], std::make_pair(2, 2));
  bresenham(0, 0, 1, 4, c);
  EXPECT_EQ(c.size(), 5u);
  EXPECT_EQ(c.back(), std::make_pair(1, 4));
}

TEST(Scan, SanitizeDropsAndCountsBadBeams) {
  LaserScan s;
  s.ranges = {1.0f, NAN, INFINITY, 0.0f, -1.0f, 0.05f, 2.0f};
  s.thetas = {0, 0, 0, 0, 0, 0, NAN};
  ScanStats st;
  const auto out = sanitize(s, 0.1f, &st);
  EXPECT_EQ(out.ranges.size(), 1u);
  EXPECT_EQ(st.nonfinite, 3);
  EXPECT_EQ(st.nonpositive, 2);
  EXPECT_EQ(st.too_short, 1);
}

TEST(Scan, MovingScanCorrectionUsesEachBeamsOwnPose) {
  // Robot moves +1 m in x during the scan; a beam at the start time, pointing +y, 1 m long, seen
  // from the end pose starts 1 m behind.
  LaserScan s;
  s.ranges = {1.0f, 1.0f};
  s.thetas = {static_cast<float>(-kPi / 2),
              static_cast<float>(-kPi / 2)};  // world angle = theta0 - theta
  s.times = {0, 100};
  const auto b = beams_in_reference_frame(s, {0, {0, 0, 0}}, {100, {1, 0, 0}}, 100, 5.0);
  EXPECT_NEAR(b[0].ox, -1.0, 1e-6);
  EXPECT_NEAR(b[0].x, -1.0, 1e-6);
  EXPECT_NEAR(b[0].y, 1.0, 1e-6);
  EXPECT_NEAR(b[1].ox, 0.0, 1e-6);
}

TEST(ParticleFilter, AngleAveragingAcrossPi) {
  EXPECT_NEAR(std::abs(mean_angle({kPi - 0.1, -kPi + 0.1}, {1, 1})), kPi, 1e-9);
  EXPECT_NEAR(mean_angle({0.1, -0.3}, {1, 1}), -0.1, 1e-3);
}

TEST(ParticleFilter, LowVarianceResamplingCopiesEachParticleFloorOrCeilOfNw) {
  PfOptions o;
  o.particles = 1000;
  o.augmented = false;
  o.resample_ess = 1.0;  // resample whenever the weights are not uniform
  ParticleFilter pf(o);
  std::mt19937_64 rng(3);
  pf.init_at({0, 0, 0}, 0.0, 0.0, rng);
  auto& p = pf.particles();
  std::vector<double> w(p.size());
  std::gamma_distribution<double> g(1.0, 1.0);
  double sum = 0;
  for (auto& x : w) sum += (x = g(rng));
  for (size_t i = 0; i < p.size(); ++i)
    p[i].pose.x = static_cast<double>(i), p[i].weight = w[i] / sum;
  ASSERT_TRUE(pf.resample(rng, nullptr));
  std::vector<int> copies(p.size(), 0);
  for (const auto& q : pf.particles()) copies[static_cast<size_t>(q.pose.x)]++;
  for (size_t i = 0; i < w.size(); ++i) {
    const double nw = 1000.0 * w[i] / sum;
    EXPECT_GE(copies[i], static_cast<int>(std::floor(nw)) - 0) << i;
    EXPECT_LE(copies[i], static_cast<int>(std::ceil(nw)) + 0) << i;
  }
}

TEST(ParticleFilter, NoResamplingWhileTheSampleSizeIsHigh) {
  PfOptions o;
  o.particles = 100;
  o.augmented = false;
  ParticleFilter pf(o);
  std::mt19937_64 rng(3);
  pf.init_at({0, 0, 0}, 0.1, 0.1, rng);
  EXPECT_NEAR(pf.ess(), 100.0, 1e-6);
  EXPECT_FALSE(pf.resample(rng, nullptr));
}

OccupancyGrid box_map() {
  // 4 m x 3 m room at 5 cm with an inner L-shaped wall: asymmetric, so the pose is unique.
  OccupancyGrid g(100, 100, 0.05, -2.5, -2.5, -100);
  auto wall = [&](double x0, double y0, double x1, double y1) {
    for (double t = 0; t <= 1.0; t += 0.002) {
      const int cx = g.cell_x(x0 + t * (x1 - x0)), cy = g.cell_y(y0 + t * (y1 - y0));
      if (g.in_bounds(cx, cy)) g.at(cx, cy) = 100;
    }
  };
  wall(-2, -1.5, 2, -1.5), wall(2, -1.5, 2, 1.5), wall(2, 1.5, -2, 1.5), wall(-2, 1.5, -2, -1.5);
  wall(0.5, 0.5, 0.5, 1.5), wall(-1.0, -0.5, 0.0, -0.5);
  return g;
}

using test::scan_from;

// The box room, its likelihood field and a scan from `truth`.
struct BoxScene {
  explicit BoxScene(const Pose2& t, int n_beams = 180) : truth(t), beams(scan_from(g, t, n_beams)) {
    f.build(g, FieldOptions{});
  }
  OccupancyGrid g = box_map();
  LikelihoodField f;
  Pose2 truth;
  std::vector<BeamPoint> beams;
};

TEST(ParticleFilter, CloudCollapsesOntoTheTruePose) {
  const BoxScene box({0.7, -0.4, 0.3});
  const auto& [g, f, truth, beams] = box;
  PfOptions o;
  o.particles = 2000;
  o.augmented = false;
  ParticleFilter pf(o);
  std::mt19937_64 rng(7);
  pf.init_at({0.6, -0.3, 0.2}, 0.15, 0.15, rng);
  for (int i = 0; i < 8; ++i) {
    pf.predict(Pose2{}, Pose2{}, rng);  // standing still: the floors keep the cloud exploring
    pf.weigh(beams, f, &g);
    pf.resample(rng, nullptr);
  }
  const Pose2 e = pf.estimate();
  EXPECT_LT(distance(e, truth), 0.03);
  EXPECT_LT(std::abs(angle_diff(e.theta, truth.theta)), 0.03);
}

TEST(ParticleFilter, InjectionIsJudgedAgainstTheAveragesItWasGiven) {
  // augmented MCL injects random particles when the fast average of the likelihood falls below
  // the slow one. A filter restarted with its old averages keeps judging against that history; a
  // fresh one starts both from its first scan and injects nothing on it.
  const BoxScene box({0.7, -0.4, 0.3});
  const auto& [g, f, truth, beams] = box;
  PfOptions o;
  o.particles = 500;
  std::mt19937_64 rng(5);
  ParticleFilter fresh(o);
  fresh.init_at(truth, 0.01, 0.01, rng);
  const double lik = fresh.weigh(beams, f, &g);
  EXPECT_EQ(fresh.averages().slow, lik);
  EXPECT_EQ(fresh.averages().fast, lik);
  fresh.resample(rng, &g);
  EXPECT_EQ(fresh.injected_last(), 0);

  ParticleFilter resumed(o);
  resumed.init_at(truth, 0.01, 0.01, rng);
  resumed.set_averages({2 * lik, lik});  // a history that fit twice as well as this scan
  resumed.weigh(beams, f, &g);
  EXPECT_NEAR(resumed.averages().slow, 2 * lik, 0.01 * lik);
  resumed.resample(rng, &g);
  EXPECT_GT(resumed.injected_last(), o.particles / 4);  // about half: 1 - fast / slow
  EXPECT_LT(resumed.injected_last(), 3 * o.particles / 4);

  EXPECT_THROW(resumed.set_averages({-1, 0}), std::invalid_argument);
  EXPECT_THROW(resumed.set_averages({std::nan(""), 0}), std::invalid_argument);
  EXPECT_NEAR(resumed.averages().slow, 2 * lik, 0.01 * lik);  // a refused pair changes nothing
}

TEST(ParticleFilter, TheCoreSpreadLeavesOutTheParticlesInjectedAcrossTheMap) {
  // a scan that fits a quarter as well as the history: about three quarters of the particles are
  // put anywhere on the map; the belief is still the tight cloud at the truth
  const BoxScene box({0.7, -0.4, 0.3});
  const auto& [g, f, truth, beams] = box;
  PfOptions o;
  o.particles = 400;
  std::mt19937_64 rng(3);
  ParticleFilter pf(o);
  pf.init_at(truth, 0.01, 0.01, rng);
  const double lik = pf.weigh(beams, f, &g);
  pf.init_at(truth, 0.01, 0.01, rng);
  pf.set_averages({4 * lik, lik});
  pf.weigh(beams, f, &g);
  ASSERT_TRUE(pf.resample(rng, &g));
  EXPECT_GT(pf.injected_last(), o.particles / 2);
  int flagged = 0;
  for (const auto& q : pf.particles()) flagged += q.injected;
  EXPECT_EQ(flagged, pf.injected_last());
  EXPECT_LT(pf.core_spread(truth), 0.05);
  EXPECT_GT(pf.spread(), 0.5);  // all of them: spread over the box
  // the next proposal draws every particle from the belief again
  pf.propose_around(truth, Eigen::Matrix3d::Identity() * 1e-4, rng);
  for (const auto& q : pf.particles()) EXPECT_FALSE(q.injected);
}

TEST(Slam, AKidnappedRobotsScanDoesNotFitAndInjectionFindsItAgain) {
  // localized at A, then the scans come from B (carried away, odometry still). The belief stays
  // tight (the particles injected across the map are left out of the core spread), so what says
  // "lost" is the scan's fit: no pose near the estimate fits. Then a particle injected where the
  // scans fit wins the resampling and the filter is at B.
  const auto room = test::pillar_room();
  const Pose2 a{-1.6, -1.4, 0.3}, b{1.9, -1.3, 2.0};
  SlamOptions o;
  o.mode = Mode::kLocalization;
  o.initial_pose = a;
  o.seed = 4;
  Slam slam(o);
  slam.set_map(room);
  double worst_fit_before = 1, worst_fit_after = 1, spread_before = 0;
  SlamUpdate u;
  for (int k = 0; k < 80; ++k) {
    const int64_t t = 100'000 * (k + 1);
    slam.add_odometry(t - 100'000, {});
    slam.add_odometry(t, {});
    u = slam.add_scan(test::course_scan(room, k < 20 ? a : b, 240, t));
    if (k == 0) continue;  // the first scan starts the filter, no match
    if (k < 20) {
      worst_fit_before = std::min(worst_fit_before, u.fit);
      spread_before = std::max(spread_before, slam.filter().core_spread(u.pose));
    } else {
      worst_fit_after = std::min(worst_fit_after, u.fit);
    }
  }
  EXPECT_LT(spread_before, 0.05);
  EXPECT_GT(worst_fit_before, 0.9);
  EXPECT_LT(worst_fit_after, 0.5);  // the mission's lost_fit
  EXPECT_LT(distance(u.pose, b), 0.05);
  EXPECT_LT(slam.filter().core_spread(u.pose), 0.05);
}

TEST(ParticleFilter, GlobalLocalizationFindsTheRobot) {
  const BoxScene box({-1.2, 0.6, -1.0});
  const auto& [g, f, truth, beams] = box;
  PfOptions o;
  o.particles = 20000;
  o.augmented = false;
  o.beam_correlation = 40;                       // a flatter likelihood while the cloud is global
  o.min_trans_std = 0.02, o.min_rot_std = 0.03;  // roughening keeps the cloud exploring
  ParticleFilter pf(o);
  std::mt19937_64 rng(11);
  pf.init_global(g, rng);
  for (int i = 0; i < 30; ++i) {
    pf.weigh(beams, f, &g);
    pf.resample(rng, nullptr);
    pf.predict(Pose2{}, Pose2{}, rng);
  }
  EXPECT_LT(distance(pf.estimate(), truth), 0.1);
}

TEST(ScanMatcher, RecoversAnOffsetPose) {
  const BoxScene box({0.2, 0.1, 0.05}, 240);
  const auto& [g, f, truth, beams] = box;
  // the guess is 0.13 m / 0.07 rad off: a motion prior that allows it (std 0.1 m, 0.1 rad)
  MatcherOptions o;
  o.prior_xy = 0.1, o.prior_theta = 0.1;
  const auto m = match_scan(f, beams, Pose2{0.3, 0.02, 0.12}, o);
  ASSERT_TRUE(m.ok);
  EXPECT_LT(distance(m.pose, truth), 0.02);
  EXPECT_LT(std::abs(angle_diff(m.pose.theta, truth.theta)), 0.01);
}

TEST(ScanMatcher, AlongAFeaturelessCorridorTheMatchFollowsTheMotionPrior) {
  // two parallel walls 1 m apart, 8 m long (ends beyond the scan's 5 m): x is unobservable
  OccupancyGrid g(200, 60, 0.05, -5.0, -1.5, -100);
  for (int cx = 0; cx < g.width; ++cx) g.at(cx, g.cell_y(-0.5)) = g.at(cx, g.cell_y(0.5)) = 100;
  LikelihoodField f;
  f.build(g, FieldOptions{});
  const Pose2 truth{0.0, 0.0, 0.0};
  const auto beams = scan_from(g, truth, 240);
  const Pose2 guess{0.03, 0.03, 0.0};  // 3 cm off along and across the corridor
  MatcherOptions o;
  o.prior_xy = 0.02, o.prior_theta = 0.02;
  const auto m = match_scan(f, beams, guess, o);
  ASSERT_TRUE(m.ok);
  EXPECT_LT(std::abs(m.pose.y - truth.y), 0.01);   // across: corrected by the walls
  EXPECT_LT(std::abs(m.pose.x - guess.x), 0.005);  // along: stays with the prior
  // and the covariance says so: along the corridor about the prior, across much tighter
  EXPECT_NEAR(std::sqrt(m.covariance(0, 0)), 0.02, 0.005);
  EXPECT_LT(std::sqrt(m.covariance(1, 1)), 0.01);
  // without the prior in the refinement the along-corridor direction is not held
  o.prior_in_refinement = false;
  const auto m2 = match_scan(f, beams, guess, o);
  EXPECT_GT(std::sqrt(m2.covariance(0, 0)), 0.05);
}

TEST(Slam, LocalizationRejectsAnEmptyMap) {
  SlamOptions o;
  o.mode = Mode::kLocalization;
  Slam s(o);
  EXPECT_THROW(s.set_map(OccupancyGrid{}), std::invalid_argument);
  EXPECT_THROW(s.set_map(OccupancyGrid(10, 10, 0.05, 0, 0, -100)),
               std::invalid_argument);  // no walls
  EXPECT_THROW(parse_mode("sideways"), std::invalid_argument);
}

TEST(Slam, AtHomeTheFrozenHomeMapPullsADriftedPoseBack) {
  // The robot stands at home; after the home map is frozen its odometry jumps 0.15 m (a slip the
  // tight simulator prior will not let the regular match undo). Matching against the frozen home
  // map alone, with a loose prior, moves the estimate back; without it the error stays.
  const auto world = box_map();
  const Pose2 truth{0.0, 0.0, 0.0};
  auto scan_at = [&](int64_t utime) {
    LaserScan sc;
    sc.utime = utime;
    for (const auto& b : scan_from(world, truth, 240)) {
      sc.ranges.push_back(std::hypot(b.x, b.y));
      sc.thetas.push_back(-std::atan2(b.y, b.x));  // course convention: angle_sign -1
    }
    return sc;
  };
  auto run = [&](double radius) {
    SlamOptions o;
    o.mode = Mode::kFull;
    o.map_size_x = o.map_size_y = 6.0, o.map_origin_x = o.map_origin_y = -3.0;
    o.resolution = 0.05;
    o.freeze_after_scans = 8;
    o.home_relocalize_radius = radius;
    o.matcher.prior_xy = 0.002, o.matcher.prior_xy_per_m = 0.01;
    o.matcher.prior_theta = 0.002, o.matcher.prior_theta_per_rad = 0.02;
    Slam slam(o);
    for (int k = 0; k < 30; ++k) {
      const int64_t t = 100'000 * (k + 1);
      const Pose2 odom = k < 10 ? Pose2{0, 0, 0} : Pose2{0.15, 0, 0};
      slam.add_odometry(t - 50'000, odom);
      slam.add_odometry(t, odom);
      slam.add_scan(scan_at(t));
    }
    return std::make_pair(distance(slam.pose(), truth), slam.home_relocalizations());
  };
  const auto [err_off, fixes_off] = run(0.0);
  const auto [err_on, fixes_on] = run(1.5);
  EXPECT_GT(err_off, 0.08);  // the regular match does not undo the slip
  EXPECT_EQ(fixes_off, 0);
  EXPECT_LT(err_on, 0.02);
  EXPECT_GE(fixes_on, 1);
}

// Global localization while turning in place (the missions' start), 3 seeds: the first scan's
// search over the whole room finds the robot beside its look-alike place (global_search_test).
TEST(Slam, GlobalLocalizationFindsTheRobotBesideALookAlikePlace) {
  const auto room = test::pillar_room();
  const Pose2 start{-1.6, -1.4, 2.02};
  auto run = [&](uint64_t seed) {
    SlamOptions o;
    o.mode = Mode::kLocalization;
    o.global_localization = true;
    o.seed = seed;
    Slam slam(o);
    slam.set_map(room);
    const double w = 0.8;  // rad/s, the mission's turn; 10 Hz scans for 1.2 turns
    for (int k = 0; k < 95; ++k) {
      const int64_t t = 100'000 * (k + 1);
      const Pose2 odom{0, 0, wrap_angle(w * t * 1e-6)};
      slam.add_odometry(t - 100'000, {0, 0, wrap_angle(w * (t - 100'000) * 1e-6)});
      slam.add_odometry(t, odom);
      slam.add_scan(test::course_scan(room, compose(start, odom), 240, t));
    }
    const Pose2 truth = compose(start, Pose2{0, 0, wrap_angle(w * 9.5)});
    return distance(slam.pose(), truth) < 0.05 &&
           std::abs(angle_diff(slam.pose().theta, truth.theta)) < 0.05;
  };
  for (uint64_t seed = 1; seed <= 3; ++seed) EXPECT_TRUE(run(seed)) << "seed " << seed;
}

TEST(Relations, MetricOnAKnownTrajectory) {
  std::vector<TimedPoseD> traj = {{1.0, {0, 0, 0}}, {2.0, {1.0, 0.1, 0.0}}, {3.0, {2, 0, 0.1}}};
  std::vector<Relation> rel = {
      {1.0, 2.0, {1.0, 0.0, 0.0}}, {2.0, 3.0, {1.0, -0.1, 0.1}}, {5.0, 6.0, {0, 0, 0}}};
  const auto e = evaluate_relations(traj, rel);
  EXPECT_EQ(e.used, 2);
  EXPECT_EQ(e.unmatched, 1);
  EXPECT_NEAR(e.trans_max, 0.1, 1e-9);  // first relation: 0.1 m lateral error
  EXPECT_NEAR(e.trans_mean, 0.05, 1e-6);
}

TEST(Carmen, MalformedLinesAreSkippedAndCounted) {
  const auto p = (std::filesystem::temp_directory_path() / "mbot_test.clf").string();
  std::ofstream(p) << "# comment\nODOM 0 0 0 0 0 0 1.0 h 1.0\n"
                   << "FLASER 3 1.0 2.0 3.0 0 0 0 0.5 0.1 0.0 10.5 host 10.5\n"
                   << "FLASER 3 1.0 2.0\n"
                   << "FLASER x\n";
  const auto log = read_carmen(p);
  ASSERT_EQ(log.scans.size(), 1u);
  EXPECT_EQ(log.bad_lines, 2);
  EXPECT_DOUBLE_EQ(log.scans[0].odom.x, 0.5);
  EXPECT_NEAR(log.scans[0].scan.thetas[0], kPi / 2,
              1e-6);  // CARMEN -90 deg in the course convention
  EXPECT_THROW(read_carmen("/nonexistent.clf"), std::runtime_error);
}

}  // namespace
}  // namespace mbot::slam
