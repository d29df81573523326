// The checkpoints a restarted process resumes from: SLAM's (slam/checkpoint.hpp: a text header,
// then the map's cells and frozen flags) and exploration's (its start and home). The first byte
// picks which.
#include "fuzz/fuzz_input.hpp"
#include "planning/exploration.hpp"
#include "slam/checkpoint.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::span<const uint8_t> body(data + 1, size - 1);
  if (data[0] % 2 == 0) {
    const auto path = mbot::fuzz::as_file(body, "slam.checkpoint");
    mbot::fuzz::expect_clean([&] { mbot::slam::read_checkpoint(path); });
  } else {
    const auto path = mbot::fuzz::as_file(body, "exploration.checkpoint");
    std::string why;
    mbot::planning::read_exploration_checkpoint(path, why);
  }
  return 0;
}
