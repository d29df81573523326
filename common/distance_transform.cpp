// Felzenszwalb-Huttenlocher exact squared Euclidean distance transform.
#include "common/distance_transform.hpp"

#include <algorithm>
#include <limits>

namespace mbot {

namespace {
constexpr float kInf = 1e20f;
}

void distance_transform_1d(const float* f, int n, float* d, int* v, float* z) {
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<float>::infinity();
  z[1] = std::numeric_limits<float>::infinity();
  for (int q = 1; q < n; ++q) {
    float s;
    while (true) {
      const int p = v[k];
      s = ((f[q] + static_cast<float>(q) * q) - (f[p] + static_cast<float>(p) * p)) /
          (2.0f * (q - p));
      if (s <= z[k] && k > 0) {
        --k;
        continue;
      }
      if (s <= z[k]) {  // k == 0: replace
        v[0] = q;
        z[0] = -std::numeric_limits<float>::infinity();
        z[1] = std::numeric_limits<float>::infinity();
        k = -1;
      }
      break;
    }
    if (k >= 0) {
      ++k;
      v[k] = q;
      z[k] = s;
      z[k + 1] = std::numeric_limits<float>::infinity();
    } else {
      k = 0;
    }
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const float dq = static_cast<float>(q - v[k]);
    d[q] = dq * dq + f[v[k]];
  }
}

std::vector<float> squared_distance_transform(const std::vector<uint8_t>& site, int w, int h) {
  std::vector<float> out(static_cast<size_t>(w) * h);
  const int n = std::max(w, h);
  std::vector<float> f(n), d(n), z(n + 1);
  std::vector<int> v(n);
  // columns
  for (int x = 0; x < w; ++x) {
    for (int y = 0; y < h; ++y) f[y] = site[static_cast<size_t>(y) * w + x] ? 0.0f : kInf;
    distance_transform_1d(f.data(), h, d.data(), v.data(), z.data());
    for (int y = 0; y < h; ++y) out[static_cast<size_t>(y) * w + x] = d[y];
  }
  // rows
  for (int y = 0; y < h; ++y) {
    float* row = &out[static_cast<size_t>(y) * w];
    std::copy(row, row + w, f.begin());
    distance_transform_1d(f.data(), w, d.data(), v.data(), z.data());
    std::copy(d.begin(), d.begin() + w, row);
  }
  return out;
}

}  // namespace mbot
