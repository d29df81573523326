// eval odometry: a real log's encoders and IMU replayed through the firmware's odometry core,
// against the log's TRUE_POSE (motion capture) and the log's own ODOMETRY.
// Clocks: the robot's messages carry the robot's clock, TRUE_POSE the logging computer's; the
// offset comes from common/clock_align.hpp (median lags refined on yaw rate, from the gyro, whose
// units the data decides). Geometry: fitted from the log (evals/odometry_fit.hpp).
// Target: the fused heading error below both encoder-only and the log's odometry.
#include <fmt/format.h>

#include <filesystem>
#include <mbot_lcm_msgs/mbot_encoder_t.hpp>
#include <mbot_lcm_msgs/mbot_imu_t.hpp>
#include <mbot_lcm_msgs/odometry_t.hpp>
#include <mbot_lcm_msgs/pose_xyt_t.hpp>

#include "common/bus_lcm.hpp"
#include "common/clock_align.hpp"
#include "common/messages_lcm.hpp"
#include "common/plot.hpp"
#include "common/trajectory.hpp"
#include "evals/drift.hpp"
#include "evals/eval_common.hpp"
#include "evals/odometry_fit.hpp"
#include "evals/odometry_log_lcm.hpp"
#include "mbot_firmware/core/odometry.hpp"
#include "mbot_firmware/firmware_settings.hpp"

namespace mbot::evals {

namespace {

using json = nlohmann::json;

json errors(const std::vector<Row>& rows, int which) {
  std::vector<Pose2> truth, odo;
  for (const auto& r : rows) {
    if (which == 2 && !r.have_logged) continue;
    truth.push_back(r.truth);
    odo.push_back(which == 0 ? r.encoder : which == 1 ? r.fused : r.logged);
  }
  const DriftStats d = drift_stats(truth, odo);
  return {{"final_pos_err_m", d.final_pos_err_m},
          {"mean_pos_err_m", d.mean_pos_err_m},
          {"mean_heading_err_deg", d.mean_heading_err_deg}};
}

void save_plot(const std::vector<Row>& rows, const std::string& log, const std::string& png_dir) {
  std::filesystem::create_directories(png_dir);
  Plot p(fmt::format("odometry replay: {}", std::filesystem::path(log).filename().string()),
         "x [m]", "y [m]");
  std::vector<double> x[4], y[4];
  for (const auto& r : rows) {
    const Pose2* ps[4] = {&r.truth, &r.encoder, &r.fused, &r.logged};
    for (int k = 0; k < 4; ++k)
      if (k < 3 || r.have_logged) x[k].push_back(ps[k]->x), y[k].push_back(ps[k]->y);
  }
  p.add_line(x[0], y[0], colors::kBlack, "TRUE_POSE");
  p.add_line(x[1], y[1], colors::kRed, "encoder (replayed)");
  p.add_line(x[2], y[2], colors::kBlue, "fused (replayed)");
  p.add_line(x[3], y[3], colors::kOrange, "log ODOMETRY");
  p.equal_aspect();
  const std::string png =
      png_dir + "/odometry_" + std::filesystem::path(log).stem().string() + ".png";
  p.save(png);
  fmt::print("  wrote {}\n", png);
}

int run_odometry_eval(const std::string& log, const std::string& json_path,
                      const std::string& png_dir, const fw::OdometryOptions& oo) {
  auto l = read_odometry_log(log);
  if (l.gyro.size() != l.enc.size())
    fmt::print("note: {} IMU vs {} encoder messages; using the latest IMU per tick\n",
               l.gyro.size(), l.enc.size());
  const double gscale = gyro_scale_to_rad(l.gyro, l.clocks.reference_heading);
  l.clocks.robot_heading = integrate_gyro(l.gyro, gscale);
  const int64_t off = align_clocks(l.clocks);
  const auto geo = fit_odometry_geometry(l.enc, l.truth, off);
  const double nominal_r = 0.042;
  const bool degrees = gscale != 1.0;
  fmt::print("log: {}\n  clock offset robot->TRUE_POSE: {:.3f} s\n", log, off * 1e-6);
  fmt::print("  gyro units in the log: {}\n", degrees ? "deg/s" : "rad/s");
  fmt::print(
      "  geometry fit: left {:.4e} m/tick, right {:.4e} m/tick, track {:.4f} m "
      "(= {:.0f} / {:.0f} ticks per rev for a {:.3f} m wheel)\n",
      geo.left_m_per_tick, geo.right_m_per_tick, geo.track_m,
      2 * kPi * nominal_r / geo.left_m_per_tick, 2 * kPi * nominal_r / geo.right_m_per_tick,
      nominal_r);
  const auto rows = replay_odometry(l, fitted_geometry(geo), gscale, off, oo);
  const auto je = errors(rows, 0), jf = errors(rows, 1), jl = errors(rows, 2);
  fmt::print("  {:<18} {:>10} {:>10} {:>12}\n", "", "final_m", "mean_m", "heading_deg");
  for (auto [n, j] : {std::pair{"encoder_odometry", je}, std::pair{"fused_odometry", jf},
                      std::pair{"log_odometry", jl}})
    fmt::print("  {:<18} {:>10.3f} {:>10.3f} {:>12.2f}\n", n, j["final_pos_err_m"].get<double>(),
               j["mean_pos_err_m"].get<double>(), j["mean_heading_err_deg"].get<double>());
  const double hf = jf["mean_heading_err_deg"], he = je["mean_heading_err_deg"],
               hlg = jl["mean_heading_err_deg"];
  const bool pass = hf < he && hf < hlg;
  write_json({{"log", log},
              {"encoder_odometry", je},
              {"fused_odometry", jf},
              {"log_odometry", jl},
              {"clock_offset_s", off * 1e-6},
              {"gyro_units", degrees ? "deg/s" : "rad/s"},
              {"geometry",
               {{"left_m_per_tick", geo.left_m_per_tick},
                {"right_m_per_tick", geo.right_m_per_tick},
                {"track_m", geo.track_m}}},
              {"bad_messages", l.bad}},
             json_path);
  if (!png_dir.empty()) save_plot(rows, log, png_dir);
  fmt::print("odometry: {}\n", pass
                                   ? "fused heading error below encoder-only and the log's odometry"
                                   : "TARGET MISSED");
  return pass ? 0 : 1;
}

struct OdometryArgs {
  std::string log, json_path, png_dir = "out/eval";
  fw::FirmwareConfig firmware;
  EvalSettings cfg;
};

int run_odometry(const OdometryArgs& a) {
  return run_odometry_eval(a.log, a.json_path, a.png_dir, a.firmware.odometry);
}

}  // namespace

void add_odometry_eval(CLI::App& app, EvalContext& ctx) {
  auto a = std::make_shared<OdometryArgs>();
  // the firmware's odometry options from a profile (the geometry is fitted from the log)
  a->cfg.settings.bind("firmware", fw::firmware_fields(a->firmware).only_flags({}));
  auto* sub =
      add_eval(app, ctx, "odometry",
               "replay a real log's encoders+IMU through the firmware odometry", a, run_odometry);
  sub->add_option("--log", a->log, "LCM log with MBOT_ENCODERS, MBOT_IMU, TRUE_POSE")->required();
}

}  // namespace mbot::evals
