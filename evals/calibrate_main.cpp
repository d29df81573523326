// calibrate: PWM sweep on the simulated robot. Each run holds every duty of the sweep until the
// wheels settle, measures wheel speed from encoder ticks, fits duty = slope * omega + intercept
// per wheel and direction; several runs (different seeds) give mean and std like the BotLab
// report's Table II. Writes the mean as the calibration file the firmware loads.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "evals/calibration_sweep.hpp"
#include "evals/eval_common.hpp"
#include "mbot_firmware/calibration.hpp"
#include "mbot_firmware/firmware_settings.hpp"
#include "sim/sim_settings.hpp"

using namespace mbot;

int main(int argc, char** argv) {
  CLI::App app{"motor calibration by PWM sweep (simulated robot)"};
  int runs = 5;
  uint64_t seed = 1;
  std::string out = fw::default_calibration_path();
  sim::SimConfig base;
  settings::Settings cfg;
  cfg.bind("sim", sim::sim_fields(base));
  cfg.add_flags(app);
  double settle_s = 0.4, measure_s = 0.6;
  app.add_option("--runs", runs, "sweep runs")->check(CLI::Range(2, 100));
  app.add_option("--seed", seed, "first seed");
  app.add_option("--out", out, "calibration file to write");
  app.add_option("--settle", settle_s, "s to wait at each duty")->check(CLI::PositiveNumber);
  app.add_option("--measure", measure_s, "s to measure at each duty")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  try {
    cfg.apply();
    const auto duties = fw::sweep_duties(0.6, 0.05);
    std::vector<fw::MotorCalibration> fits;
    for (int r = 0; r < runs; ++r) {
      const auto pts = evals::pwm_sweep(base, seed + r, duties, settle_s, measure_s);
      fits.push_back(fw::fit_calibration(pts));
      fmt::print(
          "run {}: left +{:.4f}/{:+.4f} -{:.4f}/{:+.4f}   right +{:.4f}/{:+.4f} -{:.4f}/{:+.4f}\n",
          r + 1, fits.back().slope_pos[0], fits.back().intercept_pos[0], fits.back().slope_neg[0],
          fits.back().intercept_neg[0], fits.back().slope_pos[1], fits.back().intercept_pos[1],
          fits.back().slope_neg[1], fits.back().intercept_neg[1]);
    }
    fw::MotorCalibration mean;
    auto stat = [&](auto get, const char* label) {
      double s = 0, s2 = 0;
      for (const auto& f : fits) s += get(f);
      const double m = s / fits.size();
      for (const auto& f : fits) s2 += (get(f) - m) * (get(f) - m);
      const double sd = std::sqrt(s2 / (fits.size() - 1));
      fmt::print("{:<22} {:>10.3e} {:>10.3e}\n", label, m, sd);
      return static_cast<float>(m);
    };
    fmt::print("\n{:<22} {:>10} {:>10}\n", "parameter", "mean", "std");
    for (int w = 0; w < 2; ++w) {
      const std::string wn = w == 0 ? "1 (left)" : "2 (right)";
      mean.slope_pos[w] =
          stat([w](const auto& f) { return f.slope_pos[w]; }, ("Positive Slope " + wn).c_str());
      mean.intercept_pos[w] = stat([w](const auto& f) { return f.intercept_pos[w]; },
                                   ("Positive Intercept " + wn).c_str());
      mean.slope_neg[w] =
          stat([w](const auto& f) { return f.slope_neg[w]; }, ("Negative Slope " + wn).c_str());
      mean.intercept_neg[w] = stat([w](const auto& f) { return f.intercept_neg[w]; },
                                   ("Negative Intercept " + wn).c_str());
    }
    if (auto dir = std::filesystem::path(out).parent_path(); !dir.empty())
      std::filesystem::create_directories(dir);
    fw::save_calibration(
        mean, out,
        fmt::format("mean of {} simulated PWM sweeps (./mbot calibrate, seed {})", runs, seed));
    fmt::print("\nwrote {}\n", out);
  } catch (const std::exception& e) {
    std::cerr << "calibrate: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
