// What the MBot board sends over USB serial (mbot_lcm_serial framing: FF FE len cs topic payload
// cs), through the host side of the board link (board/board_link.hpp): frames, then readings.
// The first byte sets the chunk size.
#include "board/board_link.hpp"
#include "fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const size_t chunk = 1 + data[0] % 64;
  mbot::board::BoardLink link;
  link.restart();
  int64_t t = 0;
  for (size_t at = 1; at < size; at += chunk, t += 1000) {
    link.receive({data + at, std::min(chunk, size - at)}, t);
    link.poll(t);
    link.news(t);
  }
  return 0;
}
