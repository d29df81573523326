// World file loading.
#include "sim/world.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sim/default_world.hpp"

namespace mbot::sim {

namespace {

std::vector<double> number_array(const toml::node* n, const std::string& what, size_t len,
                                 const std::string& src) {
  const auto* arr = n ? n->as_array() : nullptr;
  if (!arr)
    throw WorldError(fmt::format("{}: '{}' must be an array of {} numbers", src, what, len));
  std::vector<double> out;
  for (const auto& e : *arr) {
    auto v = e.value<double>();
    if (!v || !std::isfinite(*v))
      throw WorldError(fmt::format("{}: '{}' must hold finite numbers", src, what));
    out.push_back(*v);
  }
  if (len && out.size() != len)
    throw WorldError(
        fmt::format("{}: '{}' must have {} numbers, has {}", src, what, len, out.size()));
  return out;
}

}  // namespace

void draw_wall(OccupancyGrid& g, double x0, double y0, double x1, double y1, double thickness) {
  const double half = 0.5 * thickness;
  const double minx = std::min(x0, x1) - half, maxx = std::max(x0, x1) + half;
  const double miny = std::min(y0, y1) - half, maxy = std::max(y0, y1) + half;
  const double dx = x1 - x0, dy = y1 - y0, len2 = dx * dx + dy * dy;
  for (int cy = std::max(0, g.cell_y(miny)); cy <= std::min(g.height - 1, g.cell_y(maxy)); ++cy) {
    for (int cx = std::max(0, g.cell_x(minx)); cx <= std::min(g.width - 1, g.cell_x(maxx)); ++cx) {
      const double px = g.center_x(cx), py = g.center_y(cy);
      double t = len2 > 0 ? ((px - x0) * dx + (py - y0) * dy) / len2 : 0.0;
      t = std::clamp(t, 0.0, 1.0);
      const double d = std::hypot(px - (x0 + t * dx), py - (y0 + t * dy));
      if (d <= half + 1e-9) g.at(cx, cy) = 127;
    }
  }
}

static Pallet parse_pallet(const toml::table& t, int default_id, const std::string& src) {
  const auto pose = number_array(t["pose"].node(), "pallets.pose", 3, src);
  Pallet pl;
  // value_exact: toml++ 3.x converts a float to an integer with an unchecked cast (UB for 1e30)
  const int64_t id = t["id"].value_exact<int64_t>().value_or(default_id);
  if (id < 0 || id > 1'000'000)
    throw WorldError(fmt::format("{}: pallet id {} out of range", src, id));
  pl.id = static_cast<int>(id);
  pl.pose = {pose[0], pose[1], pose[2]};
  pl.default_tags();
  if (t["size"]) {
    const auto v = number_array(t["size"].node(), "pallets.size", 3, src);
    pl.size_x = v[0], pl.size_y = v[1], pl.height = v[2];
  }
  pl.mass_kg = t["mass"].value_or(pl.mass_kg);
  if (t["slot"]) {
    const auto v = number_array(t["slot"].node(), "pallets.slot", 3, src);
    pl.slot_width = v[0], pl.slot_height = v[1], pl.slot_spacing = v[2];
  }
  if (t["tag_sizes"]) {
    const auto v = number_array(t["tag_sizes"].node(), "pallets.tag_sizes", 2, src);
    pl.outer_tag_m = v[0], pl.inner_tag_m = v[1];
  }
  if (t["tags"]) {
    const auto v = number_array(t["tags"].node(), "pallets.tags", 4, src);
    for (int k = 0; k < 4; ++k) pl.tags[k] = static_cast<int>(v[static_cast<size_t>(k)]);
  }
  if (const std::string why = pl.problem(); !why.empty()) {
    throw WorldError(fmt::format("{}: pallet {}: {}", src, pl.id, why));
  }
  return pl;
}

World parse_world(const std::string& text, const std::string& base_dir, const std::string& src) {
  toml::table t;
  try {
    t = toml::parse(text, src);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << e.description() << " (line " << e.source().begin.line << ")";
    throw WorldError(fmt::format("{}: {}", src, os.str()));
  }
  World w;
  w.name = t["name"].value_or(std::filesystem::path(src).stem().string());
  const auto* map = t["map"].as_table();
  if (!map) throw WorldError(fmt::format("{}: missing [map] table", src));
  if (auto file = (*map)["file"].value<std::string>()) {
    std::filesystem::path p(*file);
    if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
    try {
      w.map = read_map(p.string());
    } catch (const MapError& e) {
      throw WorldError(fmt::format("{}: map: {}", src, e.what()));
    }
    // Unknown cells of a course map are not walls for the simulator; keep log-odds as they are.
  } else {
    const auto size = number_array((*map)["size"].node(), "map.size", 2, src);
    const auto origin = number_array((*map)["origin"].node(), "map.origin", 2, src);
    const double res = (*map)["resolution"].value_or(0.05);
    const double thick = (*map)["wall_thickness"].value_or(0.05);
    if (!(res > 0.0) || size[0] <= 0 || size[1] <= 0 || size[0] / res > 20000 ||
        size[1] / res > 20000)
      throw WorldError(fmt::format("{}: bad map size/resolution", src));
    w.map = OccupancyGrid(static_cast<int>(std::lround(size[0] / res)),
                          static_cast<int>(std::lround(size[1] / res)), res, origin[0], origin[1],
                          -100);
    const auto* walls = (*map)["walls"].as_array();
    if (!walls) throw WorldError(fmt::format("{}: [map] needs 'file' or 'walls'", src));
    for (const auto& seg : *walls) {
      const auto s = number_array(&seg, "map.walls[]", 4, src);
      draw_wall(w.map, s[0], s[1], s[2], s[3], thick);
    }
  }
  if (const auto* start = t["start"].as_table()) {
    const auto p = number_array((*start)["pose"].node(), "start.pose", 3, src);
    w.start = {p[0], p[1], p[2]};
  }
  const int cx = w.map.cell_x(w.start.x), cy = w.map.cell_y(w.start.y);
  if (!w.map.in_bounds(cx, cy))
    throw WorldError(
        fmt::format("{}: start ({}, {}) is outside the map", src, w.start.x, w.start.y));
  if (w.map.at(cx, cy) > 0)
    throw WorldError(fmt::format("{}: start ({}, {}) is inside a wall", src, w.start.x, w.start.y));
  if (const auto* pallets = t["pallets"].as_array()) {
    for (const auto& p : *pallets) {
      const auto* pt = p.as_table();
      if (!pt) throw WorldError(fmt::format("{}: [[pallets]] entries must be tables", src));
      w.pallets.push_back(parse_pallet(*pt, static_cast<int>(w.pallets.size()) + 1, src));
    }
  }
  if (const auto* zones = t["zones"].as_array()) {
    for (const auto& z : *zones) {
      const auto* zt = z.as_table();
      if (!zt) throw WorldError(fmt::format("{}: [[zones]] entries must be tables", src));
      const auto c = number_array((*zt)["center"].node(), "zones.center", 2, src);
      const auto s = number_array((*zt)["size"].node(), "zones.size", 2, src);
      w.zones.push_back({(*zt)["name"].value_or(std::string("zone")), c[0], c[1], s[0], s[1]});
    }
  }
  if (const auto* route = t["route"].as_array()) {
    for (const auto& r : *route) {
      const auto p = number_array(&r, "route[]", 2, src);
      const int rx = w.map.cell_x(p[0]), ry = w.map.cell_y(p[1]);
      if (!w.map.in_bounds(rx, ry) || w.map.at(rx, ry) > 0)
        throw WorldError(fmt::format("{}: route point ({}, {}) is outside the map or in a wall",
                                     src, p[0], p[1]));
      w.route.push_back({p[0], p[1], 0.0});
    }
  }
  return w;
}

World load_world(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw WorldError(fmt::format("{}: cannot open world file", path));
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_world(ss.str(), std::filesystem::path(path).parent_path().string(), path);
}

World default_world() { return parse_world(kDefaultWorldToml, ".", kDefaultWorldName); }

World load_world_or_default(const std::string& path) {
  if (path.empty() || path == "default") return default_world();
  return load_world(path);
}

OccupancyGrid start_frame_map_in_world(const World& world, const OccupancyGrid& m) {
  OccupancyGrid g = world.map;
  const Pose2 inv = inverse(world.start);
  for (int cy = 0; cy < g.height; ++cy)
    for (int cx = 0; cx < g.width; ++cx) {
      const Pose2 s = compose(inv, Pose2{g.center_x(cx), g.center_y(cy), 0});
      const int mx = m.cell_x(s.x), my = m.cell_y(s.y);
      const int8_t v = m.in_bounds(mx, my) ? m.at(mx, my) : 0;
      g.at(cx, cy) = v > 0 ? 100 : (v < 0 ? -100 : 0);
    }
  return g;
}

}  // namespace mbot::sim
