// Likelihood field from the exact distance transform.
#include "slam/likelihood_field.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/distance_transform.hpp"

namespace mbot::slam {

void FieldOptions::validate() const {
  if (!(sigma > 0) || !(max_dist > 0))
    throw std::invalid_argument("likelihood field sigma and max_dist must be > 0");
}

void LikelihoodField::build(const OccupancyGrid& g, const FieldOptions& o, int x0, int y0, int w,
                            int h) {
  sigma_ = o.sigma;
  if (w <= 0 || h <= 0) x0 = 0, y0 = 0, w = g.width, h = g.height;
  x0 = std::max(0, x0), y0 = std::max(0, y0);
  w = std::min(w, g.width - x0), h = std::min(h, g.height - y0);
  w_ = std::max(0, w), h_ = std::max(0, h);
  res_ = static_cast<float>(g.resolution);
  inv_res_ = 1.0f / res_;
  ox_ = static_cast<float>(g.origin_x + x0 * g.resolution);
  oy_ = static_cast<float>(g.origin_y + y0 * g.resolution);
  max_dist_ = static_cast<float>(o.max_dist);
  const float inv2s2 = static_cast<float>(1.0 / (2.0 * o.sigma * o.sigma));
  min_score_ = -max_dist_ * max_dist_ * inv2s2;
  std::vector<uint8_t> site(static_cast<size_t>(w_) * h_);
  occupied_ = 0;
  for (int y = 0; y < h_; ++y)
    for (int x = 0; x < w_; ++x) {
      const bool occ = g.at(x0 + x, y0 + y) > o.occupied_threshold;
      site[static_cast<size_t>(y) * w_ + x] = occ;
      occupied_ += occ;
    }
  score_.assign(site.size(), min_score_);
  dist_.assign(site.size(), max_dist_);
  if (occupied_ == 0 || site.empty()) return;
  const auto d2 = squared_distance_transform(site, w_, h_);
  for (size_t i = 0; i < d2.size(); ++i) {
    const float d = std::min(max_dist_, std::sqrt(d2[i]) * res_);
    dist_[i] = d;
    score_[i] = -d * d * inv2s2;
  }
}

double LikelihoodField::distance(double x, double y, double* gx, double* gy) const {
  // bilinear over cell centers
  const double fx = (x - ox_) * inv_res_ - 0.5, fy = (y - oy_) * inv_res_ - 0.5;
  const int ix = static_cast<int>(std::floor(fx)), iy = static_cast<int>(std::floor(fy));
  if (ix < 0 || iy < 0 || ix + 1 >= w_ || iy + 1 >= h_) {
    if (gx) *gx = 0;
    if (gy) *gy = 0;
    return max_dist_;
  }
  const double ax = fx - ix, ay = fy - iy;
  const size_t i00 = static_cast<size_t>(iy) * w_ + ix;
  const double d00 = dist_[i00], d10 = dist_[i00 + 1], d01 = dist_[i00 + w_],
               d11 = dist_[i00 + w_ + 1];
  if (gx) *gx = ((1 - ay) * (d10 - d00) + ay * (d11 - d01)) * inv_res_;
  if (gy) *gy = ((1 - ax) * (d01 - d00) + ax * (d11 - d10)) * inv_res_;
  return (1 - ay) * ((1 - ax) * d00 + ax * d10) + ay * ((1 - ax) * d01 + ax * d11);
}

}  // namespace mbot::slam
