#include "slam/global_search.hpp"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "slam/particle_filter.hpp"
#include "slam/test_scenes.hpp"

namespace mbot::slam {
namespace {

LikelihoodField fine_field(const OccupancyGrid& g) {
  LikelihoodField f;
  FieldOptions fo;
  fo.sigma = 0.03;  // the simulator profile's
  f.build(g, fo);
  return f;
}

// Poses all over the room (near walls and pillars, every heading): the search finds each to
// within 2 cm and a degree (the walls are drawn on 5 cm cells), including the corner whose
// half-turned twin matches 80% of its beams exactly.
TEST(GlobalSearch, FindsTheRobotAnywhereInTheRoom) {
  const auto room = test::pillar_room();
  const auto fine = fine_field(room);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ux(-2.3, 2.4), uy(-1.85, 1.85), ut(-kPi, kPi);
  std::vector<Pose2> poses = {{-1.6, -1.4, 2.02}, {1.7, 1.4, -1.12}};
  while (poses.size() < 12) {
    const Pose2 p{ux(rng), uy(rng), ut(rng)};
    if (room.at(room.cell_x(p.x), room.cell_y(p.y)) < 0) poses.push_back(p);  // not in a pillar
  }
  for (const auto& truth : poses) {
    const auto beams = test::scan_from(room, truth, 240);
    const auto h = global_search(room, fine, beams, MatcherOptions{});
    ASSERT_FALSE(h.empty());
    EXPECT_LT(distance(h.front().pose, truth), 0.02) << truth.x << ", " << truth.y;
    EXPECT_LT(std::abs(angle_diff(h.front().pose.theta, truth.theta)), 0.02);
    for (size_t i = 1; i < h.size(); ++i) EXPECT_LE(h[i].score, h[i - 1].score);
  }
}

// What the search replaces: a few thousand random hypotheses weighed on the same scan. Near the
// corner the best of them is often the look-alike place (why task 2 started in the wrong corner).
TEST(GlobalSearch, RandomHypothesesOftenTakeTheLookAlikePlace) {
  const auto room = test::pillar_room();
  const auto fine = fine_field(room);
  const Pose2 truth{-1.6, -1.4, 2.02};
  const auto beams = test::scan_from(room, truth, 240);
  int wrong = 0;
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    PfOptions o;
    o.augmented = false;
    ParticleFilter pf(o);
    std::mt19937_64 rng(seed);
    pf.init_global(room, rng);
    pf.weigh(beams, fine, &room);
    pf.resample(rng, nullptr);
    wrong += distance(pf.estimate(), truth) > 0.5;
  }
  EXPECT_GE(wrong, 3);
}

TEST(GlobalSearch, NothingToSearchWithAndBadOptions) {
  const auto room = test::pillar_room();
  const auto fine = fine_field(room);
  std::vector<BeamPoint> misses(100, BeamPoint{0, 0, 5, 0, false});
  EXPECT_TRUE(global_search(room, fine, misses, MatcherOptions{}).empty());
  EXPECT_TRUE(global_search(room, fine, {}, MatcherOptions{}).empty());
  GlobalSearchOptions bad;
  bad.step_xy = 0;
  const auto beams = test::scan_from(room, {0, 0, 0}, 120);
  EXPECT_THROW(global_search(room, fine, beams, MatcherOptions{}, bad), std::invalid_argument);
}

// A bound on the poses scored coarsens the positions tried, and the refinement still lands.
TEST(GlobalSearch, APoseBudgetCoarsensTheSearch) {
  const auto room = test::pillar_room();
  const auto fine = fine_field(room);
  const Pose2 truth{0.6, -1.2, 0.4};
  const auto beams = test::scan_from(room, truth, 240);
  GlobalSearchOptions o;
  o.max_poses = 20000;  // a 15 cm step in this room instead of 10 cm
  const auto h = global_search(room, fine, beams, MatcherOptions{}, o);
  ASSERT_FALSE(h.empty());
  EXPECT_LT(distance(h.front().pose, truth), 0.02);
}

}  // namespace
}  // namespace mbot::slam
