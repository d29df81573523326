// Likelihood field of a lidar endpoint (Thrun et al., Probabilistic Robotics, sec. 6.4): the
// log-likelihood of a beam ending at a point is -d^2 / (2 sigma^2), d the distance to the nearest
// occupied cell (exact distance transform), capped at max_dist. Built over the whole map or a
// window of it (SLAM on large maps rebuilds only the window around the robot).
#pragma once

#include <cstdint>
#include <vector>

#include "common/occupancy_grid.hpp"

namespace mbot::slam {

struct FieldOptions {
  double sigma = 0.05;         ///< m
  double max_dist = 0.25;      ///< m; farther points score as if at max_dist
  int occupied_threshold = 0;  ///< cells with log-odds above this are obstacles
  void validate() const;
};

class LikelihoodField {
 public:
  /// Window in cells [x0, x0 + w) x [y0, y0 + h) of the grid; w = 0 means the whole grid.
  void build(const OccupancyGrid& g, const FieldOptions& o, int x0 = 0, int y0 = 0, int w = 0,
             int h = 0);
  bool empty() const { return w_ == 0; }
  /// Log-likelihood at a world point (nearest cell; outside the window: the minimum).
  float score(float x, float y) const {
    const int cx = static_cast<int>((x - ox_) * inv_res_ + 1e4f) - 10000;
    const int cy = static_cast<int>((y - oy_) * inv_res_ + 1e4f) - 10000;
    if (static_cast<unsigned>(cx) >= static_cast<unsigned>(w_) ||
        static_cast<unsigned>(cy) >= static_cast<unsigned>(h_))
      return min_score_;
    return score_[static_cast<size_t>(cy) * w_ + cx];
  }
  /// Distance to the nearest obstacle (m), bilinear between cell centers, with its gradient.
  double distance(double x, double y, double* gx = nullptr, double* gy = nullptr) const;
  float min_score() const { return min_score_; }
  int occupied_cells() const { return occupied_; }
  double origin_x() const { return ox_; }
  double origin_y() const { return oy_; }
  double resolution() const { return res_; }
  double sigma() const { return sigma_; }
  int width() const { return w_; }
  int height() const { return h_; }

 private:
  std::vector<float> score_, dist_;
  float ox_ = 0, oy_ = 0, res_ = 0.05f, inv_res_ = 20.0f, min_score_ = 0, max_dist_ = 0;
  double sigma_ = 0.05;
  int w_ = 0, h_ = 0, occupied_ = 0;
};

}  // namespace mbot::slam
