// Odometry geometry fit (see odometry_fit.hpp).
#include "evals/odometry_fit.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/median.hpp"
#include "common/trajectory.hpp"

namespace mbot::evals {

namespace {
constexpr int64_t kGap = 200'000;  ///< the longest ground-truth gap interpolated over (us)
}  // namespace

OdometryGeometry fit_odometry_geometry(const std::vector<EncoderSample>& enc,
                                       const std::vector<TimedPose>& truth, int64_t off) {
  // Geometry fit over 0.2 s windows.
  std::vector<double> A1, A2, B, dth_v, dl_v, dr_v;
  for (size_t i = 0, j = 0; i < enc.size(); i = j) {
    j = i + 1;
    while (j < enc.size() && enc[j].utime - enc[i].utime < 200'000) ++j;
    if (j >= enc.size()) break;
    Pose2 a, b;
    if (!pose_at(truth, enc[i].utime + off, a, kGap) ||
        !pose_at(truth, enc[j].utime + off, b, kGap))
      continue;
    const Pose2 rel = relative(a, b);
    A1.push_back(enc[j].left - enc[i].left);
    A2.push_back(enc[j].right - enc[i].right);
    B.push_back(rel.x);
    dth_v.push_back(rel.theta);
  }
  std::vector<bool> use(B.size(), true);
  double k = 0;
  for (int iter = 0; iter < 4; ++iter) {
    double sxx = 0, sxy = 0;
    for (size_t i = 0; i < B.size(); ++i) {
      if (!use[i]) continue;
      const double x = 0.5 * (A1[i] + A2[i]);
      sxx += x * x, sxy += x * B[i];
    }
    if (sxx < 1e-9) throw std::runtime_error("geometry fit: the robot did not move enough");
    k = sxy / sxx;
    std::vector<double> res;
    for (size_t i = 0; i < B.size(); ++i) res.push_back(std::abs(k * 0.5 * (A1[i] + A2[i]) - B[i]));
    const double cut = 3.0 * std::max(1e-4, median(res));
    for (size_t i = 0; i < B.size(); ++i) use[i] = res[i] <= cut;
  }
  double c1 = 1 / 0.16, c2 = 0;
  std::fill(use.begin(), use.end(), true);
  for (int iter = 0; iter < 4; ++iter) {
    double s11 = 0, s12 = 0, s22 = 0, b1 = 0, b2 = 0;
    for (size_t i = 0; i < B.size(); ++i) {
      if (!use[i]) continue;
      const double x1 = k * (A2[i] - A1[i]), x2 = k * (A2[i] + A1[i]);
      s11 += x1 * x1, s12 += x1 * x2, s22 += x2 * x2, b1 += x1 * dth_v[i], b2 += x2 * dth_v[i];
    }
    const double det = s11 * s22 - s12 * s12;
    if (std::abs(det) < 1e-12)
      throw std::runtime_error("geometry fit: the robot did not turn enough");
    c1 = (s22 * b1 - s12 * b2) / det, c2 = (s11 * b2 - s12 * b1) / det;
    std::vector<double> res;
    for (size_t i = 0; i < B.size(); ++i)
      res.push_back(std::abs(c1 * k * (A2[i] - A1[i]) + c2 * k * (A2[i] + A1[i]) - dth_v[i]));
    const double cut = 3.0 * std::max(1e-3, median(res));
    for (size_t i = 0; i < B.size(); ++i) use[i] = res[i] <= cut;
  }
  const double eps = c2 / c1;
  return {k * (1 - eps), k * (1 + eps), 1.0 / c1};
}

}  // namespace mbot::evals
