// The course's .map reader (header "origin_x origin_y width height meters_per_cell", then cells).
#include "common/occupancy_grid.hpp"
#include "fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = mbot::fuzz::as_file({data, size}, "in.map");
  mbot::fuzz::expect_clean([&] { mbot::read_course_map(path); });
  return 0;
}
