// The image decoder of ./mbot detect-tags and the camera calibration (forklift/image_file.cpp:
// a JPEG by its first bytes to libjpeg-turbo, anything else to OpenCV). The first byte picks the
// file name's extension.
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
