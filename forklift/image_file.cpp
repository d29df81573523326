// load_gray: image files as 8-bit gray. JPEGs are decoded by libjpeg-turbo directly, with its
// floating-point IDCT: that is the closest to the AprilTag library's own decoder (pjpeg), with
// which its reference corner lists were made (3.6 k of 426 k pixels of its photos differ, each by
// one grey level; with the integer IDCT of OpenCV's imread twice as many). pjpeg itself is not
// used (the reference-corner test still decodes with it): the fuzzer found it asserting,
// crashing and leaking on corrupt files (docs/reliability.md). Every other format, and a JPEG
// that this decoder refuses (CMYK), goes through OpenCV.
// clang-format off
#include <cstddef>  // jpeglib.h needs size_t and FILE declared before it
#include <cstdio>
#include <jpeglib.h>
// clang-format on

#include <algorithm>
#include <csetjmp>
#include <opencv2/imgcodecs.hpp>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/text_lines.hpp"
#include "forklift/tag_detector.hpp"

namespace mbot::forklift {
namespace {

constexpr uintmax_t kMaxFileBytes = 64u << 20;
constexpr uint64_t kMaxPixels = 25'000'000;  // a 24-megapixel photo; refused before decoding

struct JpegError {
  jpeg_error_mgr mgr;
  std::jmp_buf jump;
};

[[noreturn]] void on_jpeg_error(j_common_ptr c) {
  std::longjmp(reinterpret_cast<JpegError*>(c->err)->jump, 1);
}
void on_jpeg_message(j_common_ptr, int) {}  // corrupt-data warnings: decoded as far as it goes

/// libjpeg-turbo, gray output, float IDCT; empty when it is not a JPEG it can decode. No C++
/// object with a destructor lives between setjmp and the library's longjmp.
bool decode_jpeg(std::span<const uint8_t> bytes, GrayImage& g) {
  jpeg_decompress_struct c;
  JpegError err;
  c.err = jpeg_std_error(&err.mgr);
  err.mgr.error_exit = on_jpeg_error;
  err.mgr.emit_message = on_jpeg_message;
  if (setjmp(err.jump)) {
    jpeg_destroy_decompress(&c);
    return false;
  }
  jpeg_create_decompress(&c);
  jpeg_mem_src(&c, bytes.data(), static_cast<unsigned long>(bytes.size()));
  if (jpeg_read_header(&c, TRUE) != JPEG_HEADER_OK ||
      static_cast<uint64_t>(c.image_width) * c.image_height > kMaxPixels) {
    jpeg_destroy_decompress(&c);
    return false;
  }
  c.out_color_space = JCS_GRAYSCALE;
  c.dct_method = JDCT_FLOAT;
  jpeg_start_decompress(&c);
  g.width = static_cast<int>(c.output_width), g.height = static_cast<int>(c.output_height);
  g.pixels.resize(static_cast<size_t>(g.width) * static_cast<size_t>(g.height));
  while (c.output_scanline < c.output_height) {
    JSAMPROW row = g.pixels.data() + static_cast<size_t>(c.output_scanline) * c.output_width;
    jpeg_read_scanlines(&c, &row, 1);
  }
  jpeg_finish_decompress(&c);
  jpeg_destroy_decompress(&c);
  return true;
}

GrayImage jpeg_gray(std::span<const uint8_t> bytes) {
  GrayImage g;
  if (!decode_jpeg(bytes, g) || g.pixels.empty()) return {};
  return g;
}

/// OpenCV's decoders (libpng, ...); empty on failure.
GrayImage opencv_gray(std::span<const uint8_t> bytes) {
  GrayImage g;
  cv::Mat m;
  try {
    const cv::Mat raw(1, static_cast<int>(bytes.size()), CV_8U, const_cast<uint8_t*>(bytes.data()));
    m = cv::imdecode(raw, cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception&) {
  }
  if (m.empty() || static_cast<uint64_t>(m.cols) * static_cast<uint64_t>(m.rows) > kMaxPixels)
    return g;
  g.width = m.cols, g.height = m.rows;
  g.pixels.resize(static_cast<size_t>(g.width) * static_cast<size_t>(g.height));
  for (int y = 0; y < g.height; ++y)
    std::copy_n(m.ptr<uint8_t>(y), g.width, g.pixels.begin() + static_cast<ptrdiff_t>(y) * g.width);
  return g;
}

}  // namespace

GrayImage load_gray(const std::string& path) {
  const std::string file = read_small_file(path, kMaxFileBytes, "an image");
  const std::span<const uint8_t> bytes(reinterpret_cast<const uint8_t*>(file.data()), file.size());
  const bool jpeg = bytes.size() >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF;
  GrayImage g = jpeg ? jpeg_gray(bytes) : GrayImage{};
  // Anything else, and the JPEGs ours refuses that OpenCV converts (CMYK, Adobe's YCCK).
  if (g.pixels.empty()) g = opencv_gray(bytes);
  if (g.pixels.empty())
    throw std::runtime_error(path + ": cannot read it as an image (corrupt, larger than " +
                             std::to_string(kMaxPixels / 1'000'000) +
                             " megapixels or an unknown format)");
  return g;
}

}  // namespace mbot::forklift
