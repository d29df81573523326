// Moving AI readers.
#include "planning/movingai.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "common/text_lines.hpp"

namespace mbot::planning {

CostGrid read_movingai_map(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open map", path));
  std::string word, type;
  int w = -1, h = -1;
  while (in >> word) {
    if (word == "type")
      in >> type;
    else if (word == "height")
      in >> h;
    else if (word == "width")
      in >> w;
    else if (word == "map")
      break;
    else
      throw std::runtime_error(fmt::format("{}: unexpected header word '{}'", path, word));
  }
  if (w <= 0 || h <= 0 || static_cast<int64_t>(w) * h > 100'000'000)
    throw std::runtime_error(fmt::format("{}: bad or missing width/height", path));
  if (static_cast<uint64_t>(w) * static_cast<uint64_t>(h) > bytes_left(in))
    throw std::runtime_error(fmt::format("{}: truncated: {}x{} cells claimed, {} bytes left", path,
                                         w, h, bytes_left(in)));
  CostGrid g;
  g.width = w, g.height = h;
  g.version = next_version();
  g.blocked.assign(static_cast<size_t>(w) * h, 1);
  std::string row;
  for (int y = 0; y < h; ++y) {
    if (!(in >> row))
      throw std::runtime_error(fmt::format("{}: truncated: {} of {} rows", path, y, h));
    if (static_cast<int>(row.size()) != w)
      throw std::runtime_error(
          fmt::format("{}: row {} has {} cells, expected {}", path, y, row.size(), w));
    for (int x = 0; x < w; ++x) {
      const char c = row[x];
      g.blocked[static_cast<size_t>(y) * w + x] = !(c == '.' || c == 'G' || c == 'S');
    }
  }
  return g;
}

ScenarioFile read_movingai_scen(const std::string& path) {
  ScenarioFile f;
  bool first = true;
  for_each_line(path, "scenario file", [&](const std::string& line) {
    const bool header = first && line.rfind("version", 0) == 0;
    first = false;
    if (header) return;
    std::istringstream ss(line);
    int bucket, w, h;
    std::string map;
    Scenario s;
    if (ss >> bucket >> map >> w >> h >> s.sx >> s.sy >> s.gx >> s.gy >> s.optimal)
      f.items.push_back(s);
    else
      ++f.bad_lines;
  });
  return f;
}

std::vector<CourseQuery> read_course_poses(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open poses file");
  int n = 0;
  if (!(in >> n) || n < 0 || n > 100000)
    throw std::runtime_error(path + ": bad count on the first line");
  std::vector<CourseQuery> out;
  for (int i = 0; i < n; ++i) {
    CourseQuery q{};
    int should = 0;
    if (!(in >> q.sx >> q.sy >> q.gx >> q.gy >> should) ||
        !std::isfinite(q.sx + q.sy + q.gx + q.gy))
      throw std::runtime_error(fmt::format("{}: malformed line {}", path, i + 2));
    q.should_exist = should != 0;
    out.push_back(q);
  }
  return out;
}

}  // namespace mbot::planning
