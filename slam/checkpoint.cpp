#include "slam/checkpoint.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "common/atomic_file.hpp"

namespace mbot::slam {

namespace {
constexpr int kMaxSide = 100'000;
constexpr int64_t kMaxCells = int64_t{1} << 28;  // 16 km^2 at 5 cm; more is not a map we wrote
}  // namespace

void write_checkpoint(const SlamCheckpoint& c, const std::string& path) {
  const size_t n = c.map.cells.size();
  if (n != static_cast<size_t>(c.map.width) * static_cast<size_t>(c.map.height) ||
      !(c.frozen.empty() || c.frozen.size() == n))
    throw std::runtime_error(
        "SLAM checkpoint: the map's cells or frozen flags do not fit its size");
  std::string bytes = fmt::format(
      "mbot-slam-checkpoint 2\nmode {}\nutime {}\npose {:.9g} {:.9g} {:.9g}\nodom {:.9g} {:.9g} "
      "{:.9g}\nprocessed {}\nlikelihood {:.17g} {:.17g}\ngrid {} {} {:.9g} {:.9g} {:.9g}\nfrozen "
      "{}\n",
      mode_name(c.mode), c.utime, c.pose.x, c.pose.y, c.pose.theta, c.odom.x, c.odom.y,
      c.odom.theta, c.processed, c.averages.slow, c.averages.fast, c.map.width, c.map.height,
      c.map.resolution, c.map.origin_x, c.map.origin_y, c.frozen.empty() ? 0 : 1);
  bytes.append(reinterpret_cast<const char*>(c.map.cells.data()), n);
  bytes.append(reinterpret_cast<const char*>(c.frozen.data()), c.frozen.size());
  write_file_atomically(path, bytes);
}

SlamCheckpoint read_checkpoint(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("no SLAM checkpoint " + path);
  auto bad = [&](const std::string& what) {
    return std::runtime_error(fmt::format("SLAM checkpoint {}: {}", path, what));
  };
  auto line = [&](const char* key) {
    std::string l;
    if (!std::getline(f, l) || l.size() > 200) throw bad(fmt::format("cut before '{}'", key));
    std::istringstream ss(l);
    std::string k;
    ss >> k;
    if (k != key) throw bad(fmt::format("expected '{}', found '{}'", key, l.substr(0, 40)));
    return ss;
  };
  auto finite = [&](std::istringstream ss, const char* key, int count) {
    std::vector<double> v(count);
    for (auto& x : v)
      if (!(ss >> x) || !std::isfinite(x)) throw bad(fmt::format("bad '{}' line", key));
    return v;
  };
  SlamCheckpoint c;
  std::string magic;
  if (!std::getline(f, magic) ||
      (magic != "mbot-slam-checkpoint 1" && magic != "mbot-slam-checkpoint 2"))
    throw bad("not a SLAM checkpoint (version 1 or 2)");
  const bool v2 = magic.back() == '2';
  std::string mode;
  if (!(line("mode") >> mode)) throw bad("bad 'mode' line");
  try {
    c.mode = parse_mode(mode);
  } catch (const std::invalid_argument& e) {
    throw bad(e.what());
  }
  if (!(line("utime") >> c.utime) || c.utime < 0) throw bad("bad 'utime' line");
  const auto p = finite(line("pose"), "pose", 3), o = finite(line("odom"), "odom", 3);
  c.pose = {p[0], p[1], p[2]};
  c.odom = {o[0], o[1], o[2]};
  if (!(line("processed") >> c.processed) || c.processed < 0) throw bad("bad 'processed' line");
  if (v2) {
    const auto a = finite(line("likelihood"), "likelihood", 2);
    if (a[0] < 0 || a[1] < 0) throw bad("bad 'likelihood' line");
    c.averages = {a[0], a[1]};
  }
  auto g = line("grid");
  int w = 0, h = 0;
  if (!(g >> w >> h) || w <= 0 || h <= 0 || w > kMaxSide || h > kMaxSide ||
      int64_t{w} * h > kMaxCells)
    throw bad("bad grid size");
  const auto geo = finite(std::move(g), "grid", 3);
  if (!(geo[0] > 0)) throw bad("bad grid resolution");
  int frozen = -1;
  if (!(line("frozen") >> frozen) || (frozen != 0 && frozen != 1)) throw bad("bad 'frozen' line");
  c.map = OccupancyGrid(w, h, geo[0], geo[1], geo[2]);
  const auto n = static_cast<std::streamsize>(c.map.cells.size());
  if (!f.read(reinterpret_cast<char*>(c.map.cells.data()), n)) throw bad("cut in the map's cells");
  if (frozen) {
    c.frozen.resize(c.map.cells.size());
    if (!f.read(reinterpret_cast<char*>(c.frozen.data()), n)) throw bad("cut in the frozen flags");
    for (auto& x : c.frozen) x = x != 0;
  }
  if (f.peek() != std::ifstream::traits_type::eof()) throw bad("bytes after the end");
  return c;
}

}  // namespace mbot::slam
