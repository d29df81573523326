// calibrate: PWM sweep on the simulated robot. Each run holds every duty of the sweep until the
// wheels settle, measures wheel speed from encoder ticks, fits duty = slope * omega + intercept
// per wheel and direction; several runs (different seeds) give mean and std like the BotLab
// report's Table II. Writes the mean as the calibration file the firmware loads.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "evals/eval_common.hpp"
#include "evals/sim_robot.hpp"
#include "mbot_firmware/calibration.hpp"
#include "mbot_firmware/firmware_settings.hpp"
#include "sim/sim_settings.hpp"

using namespace mbot;

namespace {
/// One sweep: a fresh robot whose motors differ a little (3% spread, as the report's std) and
/// whose wheels slip with the run's seed, held at each duty until the wheels settle.
std::vector<fw::SweepPoint> sweep(const sim::SimConfig& base, uint64_t seed,
                                  const std::vector<double>& duties, double settle_s,
                                  double measure_s) {
  evals::SimRobotConfig rc;
  rc.sim = base;
  rc.seed = seed;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 0.03);
  for (auto& m : rc.sim.motor) {
    m.slope_pos *= 1 + n(rng), m.slope_neg *= 1 + n(rng);
    m.intercept_pos *= 1 + n(rng), m.intercept_neg *= 1 + n(rng);
  }
  evals::SimRobot robot(evals::open_room(20.0), rc);
  auto& s = robot.simulator();  // the raw PWM sweep bypasses the firmware
  std::vector<fw::SweepPoint> pts;
  for (double d : duties) {
    s.set_pwm(d, d);
    s.advance_to(s.now_us() + static_cast<int64_t>(settle_s * 1e6));
    const int64_t t0 = s.now_us(), l0 = s.ticks(0), r0 = s.ticks(1);
    s.advance_to(t0 + static_cast<int64_t>(measure_s * 1e6));
    const double dt = (s.now_us() - t0) * 1e-6;
    const double k = 2 * kPi / rc.sim.ticks_per_rev / dt;
    pts.push_back({d, {(s.ticks(0) - l0) * k, (s.ticks(1) - r0) * k}});
    s.set_pose(s.world().start);  // keep the robot in the room
  }
  return pts;
}
}  // namespace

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
      const auto pts = sweep(base, seed + r, duties, settle_s, measure_s);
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
