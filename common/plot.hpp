// Minimal PNG plotting (line plots, trajectories over maps) on OpenCV's drawing functions, so
// every tool can write pictures without a Python dependency.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/occupancy_grid.hpp"

namespace mbot {

struct Color {
  unsigned char r, g, b;
};
namespace colors {
inline constexpr Color kBlack{0, 0, 0}, kRed{220, 40, 40}, kBlue{40, 90, 220}, kGreen{30, 160, 60},
    kOrange{240, 140, 20}, kPurple{140, 60, 180}, kGray{130, 130, 130}, kCyan{20, 170, 190};
inline const std::vector<Color> kCycle{kBlue, kRed, kGreen, kOrange, kPurple, kCyan, kGray};
}  // namespace colors

struct Series {
  std::vector<double> x, y;
  Color color = colors::kBlue;
  std::string label;
  int thickness = 2;
  bool dashed = false;
  bool markers = false;
  bool lines = true;  ///< false: markers only (scattered points)
};

/// One set of axes. Drawn into a PNG by save(), or tiled by save_grid().
class Plot {
 public:
  Plot(std::string title, std::string xlabel = "", std::string ylabel = "")
      : title_(std::move(title)), xlabel_(std::move(xlabel)), ylabel_(std::move(ylabel)) {}
  void add(Series s) { series_.push_back(std::move(s)); }
  void add_line(std::vector<double> x, std::vector<double> y, Color c, std::string label = "",
                bool dashed = false);
  void hline(double y, Color c, bool dashed = true);
  void equal_aspect(bool on = true) { equal_ = on; }
  void set_xrange(double lo, double hi) { xr_ = {lo, hi}; }
  void set_yrange(double lo, double hi) { yr_ = {lo, hi}; }
  /// Draws the grid (free white, occupied black, unknown gray) under the data, in world meters.
  void background(const OccupancyGrid& g) {
    bg_ = g;
    equal_ = true;
  }
  void save(const std::string& path, int width = 900, int height = 700) const;

  // Renders into a raw BGR buffer (used by save_grid).
  void render(void* mat, int width, int height) const;

 private:
  struct Painter;
  std::string title_, xlabel_, ylabel_;
  std::vector<Series> series_;
  std::vector<std::pair<double, Color>> hlines_;
  bool equal_ = false;
  std::optional<std::pair<double, double>> xr_, yr_;
  std::optional<OccupancyGrid> bg_;
};

/// Tiles plots row-major into one PNG.
void save_grid(const std::vector<Plot>& plots, int cols, const std::string& path, int cell_w = 600,
               int cell_h = 450);

}  // namespace mbot
