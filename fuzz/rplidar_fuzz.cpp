// What an RPLIDAR A1/A2 sends (descriptors, health, info, standard and express scan samples),
// through the lidar driver (lidar/rplidar_driver.hpp) and its scan assembly. The first byte sets
// the chunk size; each chunk arrives 5 ms after the one before.
#include "fuzz/fuzz_input.hpp"
#include "lidar/rplidar_driver.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const size_t chunk = 1 + data[0] % 128;
  mbot::lidar::RplidarDriver d;
  double now = 0;
  d.restart(now);
  for (size_t at = 1; at < size; at += chunk, now += 0.005)
    d.step(now, {data + at, std::min(chunk, size - at)}, static_cast<int64_t>(now * 1e6));
  return 0;
}
