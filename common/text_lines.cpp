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

}  // namespace mbot
