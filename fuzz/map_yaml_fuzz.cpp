// The map_server PGM+YAML reader. Input: the YAML text, a NUL byte, the PGM image bytes (written
// as map.pgm beside the YAML, which the seeds' "image: map.pgm" names).
#include "common/occupancy_grid.hpp"
#include "fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto [yaml, pgm] = mbot::fuzz::split_at_nul({data, size});
  mbot::fuzz::as_file(pgm, "map.pgm");
  const auto path = mbot::fuzz::as_file(yaml, "map.yaml");
  mbot::fuzz::expect_clean([&] { mbot::read_map(path); });
  return 0;
}
