// Motor calibration fit and file I/O.
#include "mbot_firmware/calibration.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>
#include <fstream>
#include <stdexcept>

namespace mbot::fw {

AffineFit fit_affine(const std::vector<double>& omega, const std::vector<double>& duty,
                     double min_omega) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (size_t i = 0; i < omega.size(); ++i) {
    if (std::abs(omega[i]) <= min_omega) continue;
    sx += omega[i];
    sy += duty[i];
    sxx += omega[i] * omega[i];
    sxy += omega[i] * duty[i];
    ++n;
  }
  AffineFit f;
  f.points = n;
  const double den = n * sxx - sx * sx;
  if (n < 2 || std::abs(den) < 1e-12) return f;
  f.slope = (n * sxy - sx * sy) / den;
  f.intercept = (sy - f.slope * sx) / n;
  return f;
}

MotorCalibration fit_calibration(const std::vector<SweepPoint>& sweep) {
  MotorCalibration c;
  for (int w = 0; w < 2; ++w) {
    std::vector<double> op, dp, on, dn;
    for (const auto& p : sweep) {
      if (p.duty > 0) op.push_back(p.omega[w]), dp.push_back(p.duty);
      if (p.duty < 0) on.push_back(p.omega[w]), dn.push_back(p.duty);
    }
    const auto fp = fit_affine(op, dp), fn = fit_affine(on, dn);
    if (fp.points < 2 || fn.points < 2)
      throw std::runtime_error(
          fmt::format("calibration: wheel {} did not move in both directions "
                      "({} forward, {} reverse points)",
                      w == 0 ? "left" : "right", fp.points, fn.points));
    c.slope_pos[w] = static_cast<float>(fp.slope);
    c.intercept_pos[w] = static_cast<float>(fp.intercept);
    c.slope_neg[w] = static_cast<float>(fn.slope);
    c.intercept_neg[w] = static_cast<float>(fn.intercept);
  }
  c.loaded = true;
  return c;
}

std::vector<double> sweep_duties(double max_duty, double step) {
  std::vector<double> d;
  for (double x = step; x <= max_duty + 1e-9; x += step) d.push_back(x);
  for (double x = step; x <= max_duty + 1e-9; x += step) d.push_back(-x);
  return d;
}

void save_calibration(const MotorCalibration& c, const std::string& path, const std::string& note) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(fmt::format("{}: cannot write calibration", path));
  out << "# Motor calibration: duty = slope * omega[rad/s] + intercept, per wheel and direction.\n";
  out << "# " << note << "\n";
  for (int w = 0; w < 2; ++w) {
    out << "[" << (w == 0 ? "left" : "right") << "]\n";
    out << fmt::format(
        "slope_pos = {:.6f}\nintercept_pos = {:.6f}\nslope_neg = {:.6f}\nintercept_neg = {:.6f}\n",
        c.slope_pos[w], c.intercept_pos[w], c.slope_neg[w], c.intercept_neg[w]);
  }
}

MotorCalibration load_calibration(const std::string& path) {
  toml::table t;
  try {
    t = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw std::runtime_error(fmt::format("{}: {}", path, e.description()));
  }
  MotorCalibration c;
  const char* names[2] = {"left", "right"};
  for (int w = 0; w < 2; ++w) {
    auto get = [&](const char* key) {
      auto v = t[names[w]][key].value<double>();
      if (!v || !std::isfinite(*v))
        throw std::runtime_error(fmt::format("{}: missing or bad {}.{}", path, names[w], key));
      return static_cast<float>(*v);
    };
    c.slope_pos[w] = get("slope_pos");
    c.intercept_pos[w] = get("intercept_pos");
    c.slope_neg[w] = get("slope_neg");
    c.intercept_neg[w] = get("intercept_neg");
    if (!(c.slope_pos[w] > 0) || !(c.slope_neg[w] > 0))
      throw std::runtime_error(fmt::format("{}: {} slopes must be positive", path, names[w]));
  }
  c.loaded = true;
  return c;
}

}  // namespace mbot::fw
