// The Dynamixel protocol 2.0 status stream (the forklift's XL-320/XL430 servos), in the chunks
// a serial port delivers: the first byte sets the chunk size.
#include "forklift/dynamixel.hpp"
#include "fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const size_t chunk = 1 + data[0] % 64;
  mbot::forklift::dxl::StreamParser p;
  for (size_t at = 1; at < size; at += chunk) {
    p.feed({data + at, std::min(chunk, size - at)});
    while (auto pkt = p.next()) {
    }
  }
  mbot::forklift::dxl::parse({data, size});
  return 0;
}
