// Line-oriented text files.
#include "common/text_lines.hpp"

#include <fstream>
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

}  // namespace mbot
