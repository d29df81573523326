// eval square: the 1 m square, 4 loops, CW and CCW, at three speed limits, on the in-process
// simulated robot (lockstep), each with the firmware's geometry calibrated to the robot and with
// its nominal geometry. Targets: tracking RMS <= 0.03 m at 0.1 m/s (calibrated: the controller's
// own error), fused heading error >= 3x below encoder-only (nominal: an uncalibrated robot's
// encoders against the gyro), no collisions, every run completed.
#include <fmt/format.h>

#include <filesystem>

#include "common/plot.hpp"
#include "evals/eval_common.hpp"
#include "evals/sim_robot.hpp"
#include "mbot_firmware/firmware_settings.hpp"
#include "sim/sim_settings.hpp"

namespace mbot::evals {

namespace {

using json = nlohmann::json;

struct SquareArgs : SimEvalArgs {
  int loops = 4;
  bool quick = false;
};

json odo_json(const OdomErrors& e) {
  return {{"final_pos_err_m", e.final_pos_err_m},
          {"mean_pos_err_m", e.mean_pos_err_m},
          {"mean_heading_err_deg", e.mean_heading_err_deg}};
}

std::vector<Pose2> square_path(int loops, bool ccw) {
  std::vector<Pose2> p;
  const double s = ccw ? 1.0 : -1.0;
  const double h = kPi / 2;
  for (int i = 0; i < loops; ++i) {
    p.push_back({1, 0, s * h});
    p.push_back({1, s * 1, s * 2 * h});
    p.push_back({0, s * 1, -s * h});
    p.push_back({0, 0, 0});
  }
  return p;
}

struct Speed {
  double v, w;
};

Plot square_plot(const Speed& sp, bool ccw, const std::vector<Pose2>& poly,
                 const std::vector<Sample>& samples) {
  Plot p(fmt::format("{:.1f} m/s, {:.2f} rad/s, {}", sp.v, sp.w, ccw ? "CCW" : "CW"), "x [m]",
         "y [m]");
  std::vector<double> tx, ty, ex, ey, fx, fy;
  for (const auto& s : samples) {
    tx.push_back(s.truth.x), ty.push_back(s.truth.y);
    ex.push_back(s.encoder.x), ey.push_back(s.encoder.y);
    fx.push_back(s.fused.x), fy.push_back(s.fused.y);
  }
  std::vector<double> px, py;
  for (const auto& q : poly) px.push_back(q.x), py.push_back(q.y);
  p.add_line(px, py, colors::kGray, "target", true);
  p.add_line(tx, ty, colors::kBlack, "true");
  p.add_line(ex, ey, colors::kRed, "encoder odometry");
  p.add_line(fx, fy, colors::kBlue, "fused odometry");
  p.equal_aspect();
  return p;
}

/// One run: prints its row, appends its JSON and plot; false when it misses a target. With the
/// firmware's geometry calibrated to the robot the run judges the controller (tracking); with the
/// nominal geometry the odometry (the gyro's heading against the encoders').
bool run_one(const SquareArgs& a, const Speed& sp, bool ccw, bool calibrated, json& runs,
             std::vector<Plot>& plots) {
  SimRobotConfig cfg;
  cfg.sim = a.sim;
  cfg.fw = calibrated ? calibrated_firmware_config(a.sim) : sim_firmware_config();
  cfg.ctrl.max_v = sp.v;
  cfg.ctrl.max_w = sp.w;
  cfg.seed = a.seed;
  SimRobot h(open_room(), cfg);
  for (int i = 0; i < 200; ++i) h.tick_command(0, 0);  // 2 s at rest: gyro bias estimate
  const auto path = square_path(a.loops, ccw);
  const auto samples = h.follow(path, 600.0);
  const auto enc = odometry_errors(samples, false), fus = odometry_errors(samples, true);
  // tracking: true pose distance to the commanded square
  std::vector<Pose2> poly = {{0, 0, 0}};
  for (int i = 0; i < 4; ++i) poly.push_back(path[i]);
  double se = 0;
  for (const auto& s : samples) {
    const double d = control::distance_to_path(poly, s.truth.x, s.truth.y);
    se += d * d;
  }
  const double rms = std::sqrt(se / std::max<size_t>(1, samples.size()));
  const int coll = h.simulator().collisions();
  const bool finished = !samples.empty() && samples.back().t < 599.0;
  fmt::print(
      "{:6.2f} {:6.2f} {:>4} {:>4} | {:9.3f} {:9.3f} {:9.2f} | {:9.3f} {:9.3f} {:9.2f} | {:8.4f} "
      "{:4d}{}\n",
      sp.v, sp.w, ccw ? "ccw" : "cw", calibrated ? "cal" : "nom", enc.final_pos_err_m,
      enc.mean_pos_err_m, enc.mean_heading_err_deg, fus.final_pos_err_m, fus.mean_pos_err_m,
      fus.mean_heading_err_deg, rms, coll, finished ? "" : "  (timed out)");
  runs.push_back({{"speed_mps", sp.v},
                  {"turn_radps", sp.w},
                  {"direction", ccw ? "ccw" : "cw"},
                  {"firmware_geometry", calibrated ? "calibrated" : "nominal"},
                  {"encoder_odometry", odo_json(enc)},
                  {"fused_odometry", odo_json(fus)},
                  {"tracking_rms_m", rms},
                  {"collisions", coll},
                  {"duration_s", samples.empty() ? 0.0 : samples.back().t},
                  {"completed", finished}});
  bool ok = true;
  if (!calibrated && fus.mean_heading_err_deg * 3.0 > enc.mean_heading_err_deg) {
    fmt::print("  MISS: fused heading error not 3x below encoder-only\n");
    ok = false;
  }
  if (calibrated && sp.v <= 0.1 + 1e-9 && rms > 0.03) {
    fmt::print("  MISS: tracking RMS {:.4f} m > 0.03 m at 0.1 m/s\n", rms);
    ok = false;
  }
  plots.push_back(square_plot(sp, ccw, poly, samples));
  return ok && coll == 0 && finished;
}

int run_square(const SquareArgs& a) {
  std::vector<Speed> speeds = {{0.1, kPi / 2}, {0.5, kPi}, {1.0, 2 * kPi}};
  if (a.quick) speeds = {{0.1, kPi / 2}};
  json runs = json::array();
  bool ok = true;
  std::vector<Plot> plots;
  std::string calib_src;
  fw::default_calibration(&calib_src);
  fmt::print("square: {} loops per run, calibration: {}\n", a.loops, calib_src);
  fmt::print("{:>6} {:>6} {:>4} {:>4} | {:>9} {:>9} {:>9} | {:>9} {:>9} {:>9} | {:>8} {:>4}\n", "v",
             "w", "dir", "geom", "enc_fin", "enc_mean", "enc_hdg", "fus_fin", "fus_mean", "fus_hdg",
             "track", "coll");
  for (const auto& sp : speeds)
    for (bool calibrated : {true, false})
      for (bool ccw : {true, false}) ok = run_one(a, sp, ccw, calibrated, runs, plots) && ok;
  write_json({{"runs", runs}, {"loops", a.loops}, {"calibration", calib_src}}, a.json_path);
  if (!a.png_dir.empty()) {
    std::filesystem::create_directories(a.png_dir);
    save_grid(plots, 2, a.png_dir + "/square_paths.png");
    fmt::print("wrote {}/square_paths.png\n", a.png_dir);
  }
  return verdict("square", ok, "all targets met");
}

}  // namespace

void add_square_eval(CLI::App& app, EvalContext& ctx) {
  auto a = std::make_shared<SquareArgs>();
  a->cfg.settings.bind("sim", sim::sim_fields(a->sim));
  auto* sub =
      add_eval(app, ctx, "square", "1 m square, CW and CCW, three speed limits", a, run_square);
  sub->add_option("--loops", a->loops, "loops per run")->check(CLI::Range(1, 100));
  sub->add_option("--seed", a->seed, "simulator seed");
  sub->add_flag("--quick", a->quick, "only the slow speed (for ctest)");
}

}  // namespace mbot::evals
