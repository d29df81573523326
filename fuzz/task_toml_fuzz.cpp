// Task files (config/tasks/*.toml): kind, world, waypoints, pallets, zones, limits.
#include "fuzz/fuzz_input.hpp"
#include "mission/task.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  mbot::fuzz::expect_clean(
      [&] { mbot::mission::parse_task(text, MBOT_SOURCE_DIR "/config/tasks", "fuzz.toml"); });
  return 0;
}
