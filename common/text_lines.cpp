// Line-oriented text files.
#include "common/text_lines.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace mbot {

void for_each_line(const std::string& path, const std::string& what,
                   const std::function<void(const std::string&)>& f) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open " + what);
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) f(line);
}

uint64_t bytes_left(std::istream& in) {
  const auto here = in.tellg();
  if (here < 0) return 0;
  in.seekg(0, std::ios::end);
  const auto end = in.tellg();
  in.seekg(here);
  return end > here ? static_cast<uint64_t>(end - here) : 0;
}

std::string read_small_file(const std::string& path, uint64_t max_bytes, const std::string& what) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  std::ifstream in(path, std::ios::binary);
  if (ec || !in) throw std::runtime_error(path + ": cannot read " + what);
  if (size > max_bytes) {
    throw std::runtime_error(path + ": " + std::to_string(size) + " bytes is more than " + what +
                             " can be (at most " + std::to_string(max_bytes >> 20) + " MB)");
  }
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace mbot
