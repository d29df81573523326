// The course's A* test poses files (count, then start, goal and should-exist per line).
#include "fuzz/fuzz_input.hpp"
#include "planning/movingai.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = mbot::fuzz::as_file({data, size}, "poses.txt");
  mbot::fuzz::expect_clean([&] { mbot::planning::read_course_poses(path); });
  return 0;
}
