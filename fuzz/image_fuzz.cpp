// The image decoder of ./mbot detect-tags and the camera calibration (forklift/tag_detector.hpp:
// baseline JPEG by the AprilTag library's pjpeg, anything else by OpenCV). The first byte picks
// the file name's extension, which picks the decoder.
#include "forklift/tag_detector.hpp"
#include "fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static const char* kExt[] = {"jpg", "png", "pgm", "bmp"};
  const auto path =
      mbot::fuzz::as_file({data + 1, size - 1}, std::string("in.") + kExt[data[0] % 4]);
  mbot::fuzz::expect_clean([&] {
    const auto g = mbot::forklift::load_gray(path);
    if (g.pixels.size() != static_cast<size_t>(g.width) * static_cast<size_t>(g.height))
      __builtin_trap();
  });
  return 0;
}
