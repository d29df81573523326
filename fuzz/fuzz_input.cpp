// Scratch files and input splitting for the fuzz targets (see fuzz_input.hpp).
#include "fuzz/fuzz_input.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace mbot::fuzz {

namespace {
const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("mbot_fuzz." + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}
}  // namespace

std::string as_file(std::span<const uint8_t> bytes, const std::string& name) {
  const auto path = (scratch_dir() / name).string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::logic_error("fuzz: cannot write the scratch file " + path);
  return path;
}

std::pair<std::string_view, std::span<const uint8_t>> split_at_nul(std::span<const uint8_t> in) {
  size_t i = 0;
  while (i < in.size() && in[i] != 0) ++i;
  const std::string_view head(reinterpret_cast<const char*>(in.data()), i);
  return {head, i < in.size() ? in.subspan(i + 1) : std::span<const uint8_t>{}};
}

}  // namespace mbot::fuzz
