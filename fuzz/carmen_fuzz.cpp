// CARMEN logs (FLASER and ODOM lines), as ./mbot slam --carmen reads them.
#include "fuzz/fuzz_input.hpp"
#include "slam/carmen.hpp"
#include "slam/replay.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = mbot::fuzz::as_file({data, size}, "in.clf");
  mbot::fuzz::expect_clean([&] { mbot::slam::from_carmen(mbot::slam::read_carmen(path)); });
  return 0;
}
