// Moving AI .scen files (version 1; bucket map w h sx sy gx gy optimal_length).
#include "fuzz/fuzz_input.hpp"
#include "planning/movingai.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = mbot::fuzz::as_file({data, size}, "in.scen");
  mbot::fuzz::expect_clean([&] { mbot::planning::read_movingai_scen(path); });
  return 0;
}
