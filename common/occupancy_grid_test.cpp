// Map file I/O: round trips, the real course maps, and malformed files.
#include "common/occupancy_grid.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace mbot {
namespace {

std::string tmp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("mbot_grid_" + name)).string();
}

TEST(CourseMap, LoadsEveryShippedMap) {
  for (const auto& e :
       std::filesystem::directory_iterator(std::string(MBOT_SHARED_DIR) + "/data/botlab/maps")) {
    const auto g = read_course_map(e.path().string());
    EXPECT_GT(g.width, 0);
    EXPECT_EQ(g.cells.size(), static_cast<size_t>(g.width) * g.height) << e.path();
  }
  const auto g =
      read_course_map(std::string(MBOT_SHARED_DIR) + "/data/botlab/maps/convex_10mx10m_5cm.map");
  EXPECT_EQ(g.width, 200);
  EXPECT_DOUBLE_EQ(g.origin_x, -5.0);
  EXPECT_DOUBLE_EQ(g.resolution, 0.05);
}

TEST(CourseMap, RoundTripsExactly) {
  OccupancyGrid g(7, 5, 0.1, -0.35, 1.0);
  for (size_t i = 0; i < g.cells.size(); ++i)
    g.cells[i] = static_cast<int8_t>(int(i * 37) % 256 - 128);
  write_course_map(g, tmp("rt.map"));
  const auto r = read_course_map(tmp("rt.map"));
  EXPECT_EQ(r.cells, g.cells);
  EXPECT_EQ(r.width, 7);
  EXPECT_DOUBLE_EQ(r.origin_x, -0.35);
}

TEST(CourseMap, TruncatedFileIsAClearError) {
  std::ofstream(tmp("trunc.map")) << "0 0 4 4 0.05\n1 2 3 4\n5 6\n";
  try {
    read_course_map(tmp("trunc.map"));
    FAIL() << "no error";
  } catch (const MapError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
}

TEST(CourseMap, BadHeaderAndValuesAreErrors) {
  std::ofstream(tmp("hdr.map")) << "zero 0 4 4 0.05\n";
  EXPECT_THROW(read_course_map(tmp("hdr.map")), MapError);
  std::ofstream(tmp("neg.map")) << "0 0 -4 4 0.05\n";
  EXPECT_THROW(read_course_map(tmp("neg.map")), MapError);
  std::ofstream(tmp("range.map")) << "0 0 1 1 0.05\n300\n";
  EXPECT_THROW(read_course_map(tmp("range.map")), MapError);
  EXPECT_THROW(read_course_map(tmp("does_not_exist.map")), MapError);
}

TEST(MapServer, RoundTripKeepsFreeOccupiedUnknown) {
  OccupancyGrid g(4, 3, 0.05, 1.0, 2.0);
  g.at(0, 0) = 100;
  g.at(1, 0) = -100;
  g.at(3, 2) = 50;
  write_map_server(g, tmp("ms.pgm"), tmp("ms.yaml"));
  const auto r = read_map(tmp("ms.yaml"));
  ASSERT_EQ(r.width, 4);
  ASSERT_EQ(r.height, 3);
  EXPECT_GT(r.at(0, 0), 0);
  EXPECT_LT(r.at(1, 0), 0);
  EXPECT_EQ(r.at(2, 1), 0);
  EXPECT_GT(r.at(3, 2), 0);
  EXPECT_DOUBLE_EQ(r.origin_y, 2.0);
}

TEST(MapServer, TruncatedImageIsAClearError) {
  std::ofstream(tmp("bad.pgm"), std::ios::binary) << "P5\n10 10\n255\nabc";
  std::ofstream(tmp("bad.yaml")) << "image: " << tmp("bad.pgm")
                                 << "\nresolution: 0.05\norigin: [0, 0, 0]\n";
  EXPECT_THROW(read_map(tmp("bad.yaml")), MapError);
}

}  // namespace
}  // namespace mbot
