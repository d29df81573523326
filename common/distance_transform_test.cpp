// The exact distance transform against brute force on seeded random grids.
#include "common/distance_transform.hpp"

#include <gtest/gtest.h>

#include <random>

namespace mbot {
namespace {

TEST(DistanceTransform, MatchesBruteForceOnRandomGrids) {
  std::mt19937 rng(42);
  for (int trial = 0; trial < 30; ++trial) {
    const int w = 1 + rng() % 40, h = 1 + rng() % 40;
    const double density = (rng() % 100) / 400.0;
    std::vector<uint8_t> site(w * h);
    std::vector<std::pair<int, int>> pts;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if ((rng() % 1000) / 1000.0 < density) site[y * w + x] = 1, pts.push_back({x, y});
    const auto d = squared_distance_transform(site, w, h);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        double best = 1e30;
        for (auto [px, py] : pts)
          best = std::min(best, double((px - x) * (px - x) + (py - y) * (py - y)));
        if (pts.empty())
          EXPECT_GE(d[y * w + x], 1e19f);
        else
          EXPECT_FLOAT_EQ(d[y * w + x], static_cast<float>(best)) << x << "," << y;
      }
    }
  }
}

TEST(DistanceTransform, SingleSiteGivesSquaredEuclideanDistance) {
  std::vector<uint8_t> s(7 * 5, 0);
  s[2 * 7 + 3] = 1;
  const auto d = squared_distance_transform(s, 7, 5);
  EXPECT_FLOAT_EQ(d[0], 9.0f + 4.0f);
  EXPECT_FLOAT_EQ(d[2 * 7 + 3], 0.0f);
  EXPECT_FLOAT_EQ(d[4 * 7 + 6], 9.0f + 4.0f);
}

}  // namespace
}  // namespace mbot
