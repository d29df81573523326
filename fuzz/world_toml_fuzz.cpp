// World files (sim/worlds/*.toml): walls, generated mazes, map files, pallets, start, route.
#include "fuzz/fuzz_input.hpp"
#include "sim/world.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  mbot::fuzz::expect_clean(
      [&] { mbot::sim::parse_world(text, MBOT_SOURCE_DIR "/sim/worlds", "fuzz.toml"); });
  return 0;
}
