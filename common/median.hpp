// The median of a sample (the upper one for an even count; 0 for none).
#pragma once

#include <algorithm>
#include <vector>

namespace mbot {

inline double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

}  // namespace mbot
