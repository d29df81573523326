// eval drift: the simulator's odometry drift beside a real robot's, on the same route. The real
// side: a log's encoders and gyro replayed through our firmware's odometry with its nominal
// geometry (a robot nobody calibrated), and the log's own ODOMETRY, against TRUE_POSE. The sim
// side: the simulated robot (the sim profile under test) driving the log's true route at the
// log's speed, its firmware odometry against the simulator's truth, over several seeds. Also
// prints what the log measures of the robot (wheel radii, effective track, gyro scale), which
// the simulator's calibrated defaults come from (docs/real-data.md). Target: the simulated
// odometry's distance from the true path and its final heading error within a factor of 2 of
// the real replay's (figures free of the ground truth's timing errors).
#include <fmt/format.h>

#include <algorithm>

#include "common/clock_align.hpp"
#include "evals/drift.hpp"
#include "evals/eval_common.hpp"
#include "evals/odometry_fit.hpp"
#include "evals/odometry_log_lcm.hpp"
#include "evals/sim_robot.hpp"
#include "mbot_firmware/firmware_settings.hpp"
#include "sim/sim_settings.hpp"

namespace mbot::evals {

namespace {

using json = nlohmann::json;

struct DriftArgs : SimEvalArgs {
  std::string log;
  int seeds = 5;
  fw::FirmwareConfig firmware;
};

json drift_json(const DriftStats& d) {
  return {{"path_m", d.path_m},
          {"final_pos_err_m", d.final_pos_err_m},
          {"mean_pos_err_m", d.mean_pos_err_m},
          {"mean_heading_err_deg", d.mean_heading_err_deg},
          {"final_heading_err_deg", d.final_heading_err_deg},
          {"mean_path_dev_m", d.mean_path_dev_m},
          {"max_path_dev_m", d.max_path_dev_m},
          {"drift_per_m_pct", d.per_m_pct},
          {"heading_drift_deg_per_m", d.heading_deg_per_m},
          {"windows", d.windows}};
}

void print_row(const std::string& name, const DriftStats& d) {
  fmt::print("  {:<34} {:>6.2f} {:>8.3f} {:>7.3f} {:>8.3f} {:>7.3f} {:>8.2f} {:>8.2f} {:>8.2f}\n",
             name, d.path_m, d.final_pos_err_m, d.mean_pos_err_m, d.mean_path_dev_m,
             d.max_path_dev_m, d.final_heading_err_deg, d.mean_heading_err_deg, d.per_m_pct);
}

/// The route: the true poses, one every 5 cm of path.
std::vector<Pose2> route_of(const std::vector<Row>& rows) {
  std::vector<Pose2> r;
  for (const auto& row : rows)
    if (r.empty() || distance(r.back(), row.truth) >= 0.05) r.push_back(row.truth);
  if (!r.empty() && distance(r.back(), rows.back().truth) > 1e-6) r.push_back(rows.back().truth);
  return r;
}

/// The log's driving speed: path length over the time the truth moved faster than 2 cm/s.
double driving_speed(const std::vector<Row>& rows) {
  double len = 0, moving = 0;
  for (size_t i = 1; i < rows.size(); ++i) {
    const double d = distance(rows[i - 1].truth, rows[i].truth), dt = rows[i].t - rows[i - 1].t;
    if (dt > 0 && d / dt > 0.02) len += d, moving += dt;
  }
  return moving > 0 ? len / moving : 0.2;
}

DriftStats sim_drift(const DriftArgs& a, const std::vector<Pose2>& route, double speed,
                     uint64_t seed) {
  SimRobotConfig cfg;
  cfg.sim = a.sim;
  cfg.fw = sim_firmware_config();
  cfg.ctrl.max_v = speed;
  cfg.seed = seed;
  SimRobot h(open_room(), cfg);
  for (int i = 0; i < 200; ++i) h.tick_command(0, 0);  // 2 s at rest, as the log's start
  const auto samples = h.follow(route, 300.0);
  std::vector<Pose2> truth, odo;
  for (const auto& s : samples) truth.push_back(s.truth), odo.push_back(s.fused);
  return drift_stats(truth, odo);
}

DriftStats mean_of(const std::vector<DriftStats>& v) {
  DriftStats m;
  for (const auto& d : v) {
    m.path_m += d.path_m, m.final_pos_err_m += d.final_pos_err_m;
    m.mean_pos_err_m += d.mean_pos_err_m, m.mean_heading_err_deg += d.mean_heading_err_deg;
    m.per_m_pct += d.per_m_pct, m.heading_deg_per_m += d.heading_deg_per_m;
    m.windows += d.windows;
    m.final_heading_err_deg += d.final_heading_err_deg;
    m.mean_path_dev_m += d.mean_path_dev_m, m.max_path_dev_m += d.max_path_dev_m;
  }
  const double n = std::max<size_t>(1, v.size());
  m.path_m /= n, m.final_pos_err_m /= n, m.mean_pos_err_m /= n, m.mean_heading_err_deg /= n;
  m.per_m_pct /= n, m.heading_deg_per_m /= n;
  m.final_heading_err_deg /= n, m.mean_path_dev_m /= n, m.max_path_dev_m /= n;
  return m;
}

/// What the log measures of the robot, in the simulator's terms: the wheels' mean radius and the
/// effective track from the totals of the replay with the nominal geometry (distance and heading
/// against the truth's), the left/right split from the windowed fit (evals/odometry_fit.hpp,
/// whose absolute scale the ground truth's lag biases), the gyro scale.
json measured_robot(const OdometryLog& l, const OdometryGeometry& geo, double gscale, int64_t off,
                    const std::vector<Row>& rows, const fw::RobotGeometry& nominal,
                    const sim::SimConfig& sc) {
  std::vector<HeadingSample> rates, truth;
  for (const auto& g : l.gyro) rates.push_back({g.utime, g.theta * gscale});
  for (const auto& t : l.truth) truth.push_back({t.utime - off, t.pose.theta});
  const double gyro = gyro_scale_error(rates, truth);
  std::vector<double> t;
  std::vector<Pose2> tp, ep;
  for (const auto& r : rows) t.push_back(r.t), tp.push_back(r.truth), ep.push_back(r.encoder);
  const OdometryScales k = odometry_scales(t, tp, ep);
  const double r_mean = (nominal.wheel_radius[0] + nominal.wheel_radius[1]) / 2.0 / k.distance;
  const double split =
      (geo.left_m_per_tick - geo.right_m_per_tick) / (geo.left_m_per_tick + geo.right_m_per_tick);
  const double rl = r_mean * (1 + split), rr = r_mean * (1 - split);
  const double track = nominal.track * k.heading / k.distance;
  const double scrub = 1.0 - sc.track / track;
  fmt::print(
      "  measured: nominal geometry's distance x{:.4f}, heading x{:.4f} of the truth's: wheel "
      "radius left {:.4f} m, right {:.4f} m; effective track {:.4f} m = turn scrub {:.3f} for the "
      "simulator's {:.3f} m track; gyro scale {:.4f}\n",
      k.distance, k.heading, rl, rr, track, scrub, sc.track, gyro);
  fmt::print(
      "  simulator: wheel radius left {:.4f} m, right {:.4f} m; turn scrub {:.3f}; gyro scale "
      "{:.4f}; slip {:.4f}\n",
      sc.wheel_radius[0], sc.wheel_radius[1], sc.turn_scrub, sc.gyro_scale, sc.slip_std);
  return {{"distance_scale", k.distance}, {"heading_scale", k.heading},
          {"wheel_radius_m", {rl, rr}},   {"effective_track_m", track},
          {"turn_scrub", scrub},          {"gyro_scale", gyro}};
}

int run_drift(const DriftArgs& a) {
  auto l = read_odometry_log(a.log);
  const double gscale = gyro_scale_to_rad(l.gyro, l.clocks.reference_heading);
  l.clocks.robot_heading = integrate_gyro(l.gyro, gscale);
  const int64_t off = align_clocks(l.clocks);
  const auto geo = fit_odometry_geometry(l.enc, l.truth, off);
  fmt::print("drift: {} (clock offset {:.3f} s)\n", a.log, off * 1e-6);
  const auto rows = replay_odometry(l, a.firmware.geometry, gscale, off, a.firmware.odometry);
  const json robot = measured_robot(l, geo, gscale, off, rows, a.firmware.geometry, a.sim);
  std::vector<Pose2> truth, fused, lt, lo;
  for (const auto& r : rows) {
    truth.push_back(r.truth), fused.push_back(r.fused);
    if (r.have_logged) lt.push_back(r.truth), lo.push_back(r.logged);
  }
  const DriftStats real = drift_stats(truth, fused), logged = drift_stats(lt, lo);
  const auto route = route_of(rows);
  const double speed = driving_speed(rows);
  std::vector<DriftStats> runs;
  json sim_runs = json::array();
  for (int s = 1; s <= a.seeds; ++s) {
    runs.push_back(sim_drift(a, route, speed, a.seed + static_cast<uint64_t>(s) - 1));
    sim_runs.push_back(drift_json(runs.back()));
  }
  const DriftStats sim = mean_of(runs);
  fmt::print("  route {:.2f} m at {:.2f} m/s\n", real.path_m, speed);
  fmt::print("  {:<34} {:>6} {:>8} {:>7} {:>8} {:>7} {:>8} {:>8} {:>8}\n", "odometry", "path_m",
             "final_m", "mean_m", "pathdev", "pathmax", "fin_hdg", "mean_hdg", "drift_%");
  print_row("real: firmware replay, nominal geom", real);
  print_row("real: the log's ODOMETRY", logged);
  print_row(fmt::format("sim: firmware, mean of {} seeds", a.seeds), sim);
  // The comparison: the distance from the true path and the final heading error, the figures
  // free of the ground truth's timing (the errors at the same instant are printed too, but a real
  // log's carry the ground truth's lag in every acceleration and turn).
  auto within = [](double s, double r) { return r > 0 && s >= 0.5 * r && s <= 2.0 * r; };
  const bool ok = within(sim.mean_path_dev_m, real.mean_path_dev_m) &&
                  within(sim.final_heading_err_deg, real.final_heading_err_deg);
  write_json({{"log", a.log},
              {"measured_robot", robot},
              {"real_replay", drift_json(real)},
              {"real_log_odometry", drift_json(logged)},
              {"sim_mean", drift_json(sim)},
              {"sim_runs", sim_runs},
              {"speed_mps", speed}},
             a.json_path);
  return verdict("drift", ok,
                 "simulated distance from the true path and final heading error within a factor "
                 "of 2 of the real robot's on its route");
}

}  // namespace

void add_drift_eval(CLI::App& app, EvalContext& ctx) {
  auto a = std::make_shared<DriftArgs>();
  a->cfg.settings.bind("sim", sim::sim_fields(a->sim));
  a->cfg.settings.bind("firmware", fw::firmware_fields(a->firmware).only_flags({}));
  a->cfg.default_profiles = {"sim/mbot"};
  a->log = std::string(MBOT_SHARED_DIR) + "/data/botlab/logs/sweep_drive_square_10mx10m_5cm.log";
  auto* sub = add_eval(app, ctx, "drift",
                       "the simulator's odometry drift beside a real log's, on the log's route", a,
                       run_drift);
  sub->add_option("--log", a->log, "LCM log with MBOT_ENCODERS, MBOT_IMU, TRUE_POSE");
  sub->add_option("--seeds", a->seeds, "simulated runs")->check(CLI::Range(1, 100));
  sub->add_option("--seed", a->seed, "first simulator seed");
}

}  // namespace mbot::evals
