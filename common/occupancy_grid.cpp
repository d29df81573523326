// Occupancy grid storage and map file formats (course .map, map_server PGM+YAML).
#include "common/occupancy_grid.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "common/text_lines.hpp"

namespace mbot {

namespace {
constexpr int kMaxCells = 100'000'000;  // 10 km x 10 km at 1 cm; guards absurd headers

void check_dims(const std::string& path, int w, int h, double res) {
  if (w <= 0 || h <= 0 || static_cast<int64_t>(w) * h > kMaxCells)
    throw MapError(fmt::format("{}: bad map size {} x {}", path, w, h));
  if (!(res > 0.0) || !std::isfinite(res))
    throw MapError(fmt::format("{}: bad resolution {}", path, res));
}
}  // namespace

OccupancyGrid::OccupancyGrid(int w, int h, double res, double ox, double oy, int8_t fill)
    : origin_x(ox),
      origin_y(oy),
      resolution(res),
      width(w),
      height(h),
      cells(static_cast<size_t>(w) * static_cast<size_t>(h), fill) {}

namespace {
/// floor(v) as an int; far outside any grid (and NaN) to +-2^30, outside every grid's cells.
int to_cell(double v) {
  constexpr double kFar = 1 << 30;
  if (!(v > -kFar)) return -(1 << 30);
  if (v > kFar) return 1 << 30;
  return static_cast<int>(std::floor(v));
}
}  // namespace

int OccupancyGrid::cell_x(double x) const { return to_cell((x - origin_x) / resolution); }
int OccupancyGrid::cell_y(double y) const { return to_cell((y - origin_y) / resolution); }

OccupancyGrid read_course_map(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw MapError(fmt::format("{}: cannot open map file", path));
  double ox, oy, res;
  int w, h;
  if (!(in >> ox >> oy >> w >> h >> res))
    throw MapError(
        fmt::format("{}: bad header, expected 'origin_x origin_y width height "
                    "meters_per_cell'",
                    path));
  if (!std::isfinite(ox) || !std::isfinite(oy))
    throw MapError(fmt::format("{}: origin is not finite", path));
  check_dims(path, w, h, res);
  // every cell takes a number and a separator: a header claiming more cells than that is refused
  // before they are allocated
  const uint64_t left = bytes_left(in);
  if (static_cast<uint64_t>(w) * static_cast<uint64_t>(h) > left / 2 + 1)
    throw MapError(
        fmt::format("{}: truncated: the header claims {}x{} cells, the file holds at most {}", path,
                    w, h, left / 2 + 1));
  OccupancyGrid g(w, h, res, ox, oy);
  for (size_t i = 0; i < g.cells.size(); ++i) {
    long v;
    if (!(in >> v)) {
      throw MapError(fmt::format("{}: truncated or malformed: read {} of {} cells ({}x{})", path, i,
                                 g.cells.size(), w, h));
    }
    if (v < -128 || v > 127)
      throw MapError(fmt::format("{}: cell {} has log-odds {} outside [-128, 127]", path, i, v));
    g.cells[i] = static_cast<int8_t>(v);
  }
  std::string extra;
  if (in >> extra)
    throw MapError(fmt::format("{}: unexpected data after {} cells", path, g.cells.size()));
  return g;
}

void write_course_map(const OccupancyGrid& g, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw MapError(fmt::format("{}: cannot write", path));
  out << g.origin_x << ' ' << g.origin_y << ' ' << g.width << ' ' << g.height << ' ' << g.resolution
      << '\n';
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      out << static_cast<int>(g.at(x, y)) << (x + 1 < g.width ? ' ' : '\n');
    }
  }
  if (!out) throw MapError(fmt::format("{}: write failed", path));
}

namespace {
std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t\r\"'");
  const auto e = s.find_last_not_of(" \t\r\"'");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

// Reads a binary (P5) or ASCII (P2) PGM.
std::vector<int> read_pgm(const std::string& path, int& w, int& h, int& maxval) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MapError(fmt::format("{}: cannot open image", path));
  auto token = [&]() {
    std::string t;
    char c;
    while (in.get(c)) {
      if (c == '#') {
        std::string line;
        std::getline(in, line);
        continue;
      }
      if (std::isspace(static_cast<unsigned char>(c))) {
        if (!t.empty()) break;
        continue;
      }
      t += c;
      if (t.size() > 16)
        throw MapError(fmt::format("{}: not a PGM (a {}-character word)", path, t.size()));
    }
    return t;
  };
  const std::string magic = token();
  if (magic != "P5" && magic != "P2")
    throw MapError(fmt::format("{}: not a PGM (magic '{}')", path, magic));
  try {
    w = std::stoi(token());
    h = std::stoi(token());
    maxval = std::stoi(token());
  } catch (const std::exception&) {
    throw MapError(fmt::format("{}: bad PGM header", path));
  }
  if (w <= 0 || h <= 0 || static_cast<int64_t>(w) * h > kMaxCells || maxval <= 0 || maxval > 65535)
    throw MapError(fmt::format("{}: bad PGM size {}x{} maxval {}", path, w, h, maxval));
  const uint64_t pixels = static_cast<uint64_t>(w) * static_cast<uint64_t>(h);
  const uint64_t left = bytes_left(in);
  if (magic == "P5" ? pixels * (maxval > 255 ? 2 : 1) > left : pixels > left / 2 + 1)
    throw MapError(
        fmt::format("{}: truncated PGM: {}x{} pixels claimed, {} bytes left", path, w, h, left));
  std::vector<int> px(static_cast<size_t>(w) * h);
  if (magic == "P5") {
    const int bytes = maxval > 255 ? 2 : 1;
    std::vector<unsigned char> buf(px.size() * bytes);
    in.read(reinterpret_cast<char*>(buf.data()), static_cast<std::streamsize>(buf.size()));
    if (static_cast<size_t>(in.gcount()) != buf.size())
      throw MapError(
          fmt::format("{}: truncated PGM ({} of {} bytes)", path, in.gcount(), buf.size()));
    for (size_t i = 0; i < px.size(); ++i)
      px[i] = bytes == 1 ? buf[i] : (buf[2 * i] << 8 | buf[2 * i + 1]);
  } else {
    for (size_t i = 0; i < px.size(); ++i) {
      const std::string t = token();
      if (t.empty()) throw MapError(fmt::format("{}: truncated PGM", path));
      int v = -1;
      const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
      if (ec != std::errc() || end != t.data() + t.size() || v < 0 || v > maxval)
        throw MapError(fmt::format("{}: pixel {} is '{}', not a value in 0..{}", path, i, t, maxval));
      px[i] = v;
    }
  }
  return px;
}
}  // namespace

OccupancyGrid read_map_server_yaml(const std::string& yaml_path) {
  std::ifstream in(yaml_path);
  if (!in) throw MapError(fmt::format("{}: cannot open", yaml_path));
  std::string image;
  double res = -1, ox = 0, oy = 0, occ = 0.65, fre = 0.196;
  int negate = 0;
  bool have_origin = false;
  std::string line;
  while (std::getline(in, line)) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line = line.substr(0, hash);
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    const std::string key = trim(line.substr(0, colon));
    const std::string val = trim(line.substr(colon + 1));
    try {
      if (key == "image")
        image = val;
      else if (key == "resolution")
        res = std::stod(val);
      else if (key == "occupied_thresh")
        occ = std::stod(val);
      else if (key == "free_thresh")
        fre = std::stod(val);
      else if (key == "negate")
        negate = std::stoi(val);
      else if (key == "origin") {
        std::string v = val;
        std::replace(v.begin(), v.end(), '[', ' ');
        std::replace(v.begin(), v.end(), ']', ' ');
        std::replace(v.begin(), v.end(), ',', ' ');
        std::istringstream os(v);
        if (!(os >> ox >> oy)) throw MapError("origin");
        have_origin = true;
      }
    } catch (const std::exception&) {
      throw MapError(fmt::format("{}: bad value for '{}': '{}'", yaml_path, key, val));
    }
  }
  if (image.empty()) throw MapError(fmt::format("{}: no 'image' key", yaml_path));
  if (!have_origin) throw MapError(fmt::format("{}: no 'origin' key", yaml_path));
  std::filesystem::path img(image);
  if (img.is_relative()) img = std::filesystem::path(yaml_path).parent_path() / img;
  int w, h, maxval;
  const auto px = read_pgm(img.string(), w, h, maxval);
  check_dims(yaml_path, w, h, res);
  OccupancyGrid g(w, h, res, ox, oy);
  for (int row = 0; row < h; ++row) {
    for (int x = 0; x < w; ++x) {
      const double v = static_cast<double>(px[static_cast<size_t>(row) * w + x]) / maxval;
      const double p = negate ? v : 1.0 - v;  // probability occupied
      int8_t lo = 0;
      if (p > occ)
        lo = 100;
      else if (p < fre)
        lo = -100;
      g.at(x, h - 1 - row) = lo;  // image row 0 is the top (max y)
    }
  }
  return g;
}

void write_map_server(const OccupancyGrid& g, const std::string& pgm_path,
                      const std::string& yaml_path) {
  std::ofstream img(pgm_path, std::ios::binary);
  if (!img) throw MapError(fmt::format("{}: cannot write", pgm_path));
  img << "P5\n" << g.width << ' ' << g.height << "\n255\n";
  for (int row = 0; row < g.height; ++row) {
    for (int x = 0; x < g.width; ++x) {
      const int8_t lo = g.at(x, g.height - 1 - row);
      const unsigned char v = lo > 0 ? 0 : (lo < 0 ? 254 : 205);
      img.put(static_cast<char>(v));
    }
  }
  std::ofstream y(yaml_path);
  if (!y) throw MapError(fmt::format("{}: cannot write", yaml_path));
  y << "image: " << std::filesystem::path(pgm_path).filename().string() << "\n"
    << "resolution: " << g.resolution << "\n"
    << "origin: [" << g.origin_x << ", " << g.origin_y << ", 0.0]\n"
    << "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
}

OccupancyGrid read_map(const std::string& path) {
  const auto ext = std::filesystem::path(path).extension().string();
  if (ext == ".yaml" || ext == ".yml") return read_map_server_yaml(path);
  return read_course_map(path);
}

}  // namespace mbot
