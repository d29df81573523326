// What the camera has looked at, on a small room: the sector, the range, the shadow of a wall,
// the places a pallet could still hide, and the marks kept when the map changes its extent.
#include "mission/camera_coverage.hpp"
#include "mission/test_rooms.hpp"

#include <gtest/gtest.h>

namespace mbot::mission {
namespace {

// A 4 m x 4 m room (5 cm cells, origin at its centre): walls around and a wall from (0.5, -0.5)
// to (0.6, 0.5).
OccupancyGrid room() {
  return test::walled_room([](int x, int y) { return x >= 50 && x < 52 && y >= 30 && y < 50; });
}

TEST(CameraCoverage, AFrameLooksAtItsSectorWithinRangeUpToTheFirstWall) {
  const OccupancyGrid g = room();
  CameraCoverage c;  // 1.8 m, 25 deg each side
  c.mark(g, {0, 0, kPi / 2});  // looking north
  EXPECT_TRUE(c.looked(g, 0.0, 1.0));
  EXPECT_TRUE(c.looked(g, 0.3, 1.0));    // 16.7 deg off the heading
  EXPECT_FALSE(c.looked(g, 0.6, 1.0));   // 31 deg off
  EXPECT_FALSE(c.looked(g, 0.0, -1.0));  // behind
  EXPECT_FALSE(c.looked(g, 0.0, 1.85));  // beyond the range
  c.mark(g, {0, 0, 0});  // looking east, at the wall 0.5 m away
  EXPECT_TRUE(c.looked(g, 0.45, 0.0));
  EXPECT_FALSE(c.looked(g, 1.0, 0.0));  // in its shadow
}

TEST(CameraCoverage, APalletCanHideOnlyWhereItsWholeFootprintIsFreeAndUnlooked) {
  const OccupancyGrid g = room();
  CameraCoverage c;
  const auto at = [&](const std::vector<uint8_t>& h, double x, double y) {
    return h[static_cast<size_t>(g.cell_y(y)) * g.width + g.cell_x(x)] != 0;
  };
  auto h = c.hiding(g, 0.075, 0.075);
  EXPECT_TRUE(at(h, -1.0, 0.0));
  EXPECT_TRUE(at(h, -1.8, 0.0));   // its footprint touches the wall's face, not the wall
  EXPECT_FALSE(at(h, -1.88, 0.0)); // its footprint would be in the wall
  EXPECT_FALSE(at(h, 0.55, 0.0));  // in the wall
  c.mark(g, {0, 0, kPi / 2});
  h = c.hiding(g, 0.075, 0.075);
  EXPECT_FALSE(at(h, 0.0, 1.0));
  EXPECT_FALSE(at(h, 0.45, 0.9));  // its footprint reaches into the sector (at 25 deg: 0.42)
  EXPECT_TRUE(at(h, 0.75, 0.9));
  EXPECT_TRUE(at(h, 0.0, -1.0));
}

TEST(CameraCoverage, AFullTurnLooksAtEverythingInViewButNotBehindTheWall) {
  const OccupancyGrid g = room();
  CameraCoverage c;
  const auto h0 = c.hiding(g, 0.075, 0.075);
  const int before = c.in_view(g, h0, -0.5, 0.0);
  EXPECT_GT(before, 500);  // about pi * 1.8^2 m^2 less the room's edges, at 400 cells per m^2
  for (double a = 0; a < 2 * kPi; a += 0.3) c.mark(g, {-0.5, 0.0, a});
  const auto h1 = c.hiding(g, 0.075, 0.075);
  EXPECT_EQ(c.in_view(g, h1, -0.5, 0.0), 0);
  EXPECT_GT(c.in_view(g, h1, 1.2, 0.0), 50);  // behind the wall
  EXPECT_GT(c.looked_fraction(g), 0.4);
  EXPECT_LT(c.looked_fraction(g), 0.8);
}

TEST(CameraCoverage, TheMarksFollowTheMapWhenItGrows) {
  const OccupancyGrid g = room();
  CameraCoverage c;
  c.mark(g, {0, 0, kPi / 2});
  OccupancyGrid bigger(120, 100, 0.05, -3.0, -2.5, -100);  // another extent and origin
  c.mark(bigger, {0, 0, -kPi / 2});                        // and now looking south
  EXPECT_TRUE(c.looked(bigger, 0.0, 1.0));
  EXPECT_TRUE(c.looked(bigger, 0.0, -1.0));
  EXPECT_FALSE(c.looked(bigger, -1.0, 0.0));
  EXPECT_FALSE(c.looked(g, 0.0, 1.0));  // asked on a map of another geometry: nothing known
}

}  // namespace
}  // namespace mbot::mission
