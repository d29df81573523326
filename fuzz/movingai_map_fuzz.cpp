// Moving AI .map files (type octile, height, width, map rows).
#include "fuzz/fuzz_input.hpp"
#include "planning/movingai.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = mbot::fuzz::as_file({data, size}, "in.map");
  mbot::fuzz::expect_clean([&] { mbot::planning::read_movingai_map(path); });
  return 0;
}
