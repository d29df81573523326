// Occupancy grid in int8 log-odds, and reading/writing the map formats the stack uses:
// the course .map text format and ROS map_server PGM+YAML.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace mbot {

/// Raised for unreadable or malformed map files; the message names the file and the problem.
class MapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct OccupancyGrid {
  double origin_x = 0.0;  ///< world x of the lower-left corner of cell (0, 0)
  double origin_y = 0.0;
  double resolution = 0.05;  ///< meters per cell
  int width = 0;
  int height = 0;
  std::vector<int8_t> cells;  ///< row-major, row 0 at origin_y, log-odds (>0 occupied, <0 free)

  OccupancyGrid() = default;
  OccupancyGrid(int w, int h, double res, double ox, double oy, int8_t fill = 0);

  bool in_bounds(int cx, int cy) const { return cx >= 0 && cy >= 0 && cx < width && cy < height; }
  int8_t at(int cx, int cy) const { return cells[static_cast<size_t>(cy) * width + cx]; }
  int8_t& at(int cx, int cy) { return cells[static_cast<size_t>(cy) * width + cx]; }
  /// Cell containing a world point (floor); may be out of bounds.
  int cell_x(double x) const;
  int cell_y(double y) const;
  double center_x(int cx) const { return origin_x + (cx + 0.5) * resolution; }
  double center_y(int cy) const { return origin_y + (cy + 0.5) * resolution; }
  double size_x() const { return width * resolution; }
  double size_y() const { return height * resolution; }
  /// True when the cell is out of bounds or its log-odds exceeds the threshold.
  bool is_occupied(int cx, int cy, int8_t threshold = 0) const {
    return !in_bounds(cx, cy) || at(cx, cy) > threshold;
  }
};

/// Course .map: header "origin_x origin_y width height meters_per_cell", then height rows of
/// width integer log-odds. Throws MapError on a truncated file, bad numbers or values out of range.
OccupancyGrid read_course_map(const std::string& path);
void write_course_map(const OccupancyGrid& grid, const std::string& path);

/// ROS map_server YAML + PGM. Free cells become -100 log-odds, occupied +100, unknown 0.
OccupancyGrid read_map_server_yaml(const std::string& yaml_path);
void write_map_server(const OccupancyGrid& grid, const std::string& pgm_path,
                      const std::string& yaml_path);

/// Reads either format by extension (.map or .yaml).
OccupancyGrid read_map(const std::string& path);

}  // namespace mbot
