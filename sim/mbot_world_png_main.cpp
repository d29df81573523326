// mbot_world_png: draws a world file (map, start pose, evaluation route) into a PNG.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include "common/plot.hpp"
#include "sim/world.hpp"

int main(int argc, char** argv) {
  CLI::App app{"draw a world file"};
  std::string world, out = "world.png";
  app.add_option("world", world, "world TOML (or 'default')")->required();
  app.add_option("--out", out, "PNG to write");
  CLI11_PARSE(app, argc, argv);
  try {
    const auto w = mbot::sim::load_world_or_default(world);
    mbot::Plot p(fmt::format("world '{}'", w.name), "x [m]", "y [m]");
    p.background(w.map);
    std::vector<double> rx = {w.start.x}, ry = {w.start.y};
    for (const auto& q : w.route) rx.push_back(q.x), ry.push_back(q.y);
    if (!w.route.empty()) p.add_line(rx, ry, mbot::colors::kRed, "route");
    mbot::Series s;
    s.x = {w.start.x};
    s.y = {w.start.y};
    s.color = mbot::colors::kGreen;
    s.label = "start";
    s.markers = true;
    p.add(s);
    p.save(out, 900, 900);
    fmt::print("wrote {}\n", out);
  } catch (const std::exception& e) {
    std::cerr << "mbot_world_png: " << e.what() << "\n";
    return 2;
  }
}
