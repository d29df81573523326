// Exact Euclidean distance transform (Felzenszwalb & Huttenlocher, "Distance Transforms of Sampled
// Functions", 2012): two passes of the 1D lower-envelope-of-parabolas algorithm, linear in the
// number of cells. Used by the lidar likelihood field and the planner's obstacle distance grid.
#pragma once

#include <cstdint>
#include <vector>

namespace mbot {

/// Squared distance, in cells, from every cell to the nearest cell where `is_site` is true.
/// Cells with no site at all get a very large value (>= 1e20).
std::vector<float> squared_distance_transform(const std::vector<uint8_t>& is_site, int width,
                                              int height);

/// 1D transform of f (f[i] = 0 at sites, large elsewhere) into d; exposed for tests.
void distance_transform_1d(const float* f, int n, float* d, int* v, float* z);

}  // namespace mbot
