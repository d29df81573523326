// Real-log odometry evaluation (see odometry_eval.hpp).
//
// Clocks: the robot's messages carry the robot's clock, TRUE_POSE the logging computer's. We map
// robot time to log time with the median of (event timestamp - utime) over the robot's messages,
// then refine that offset by matching the gyro's yaw rate to TRUE_POSE's yaw rate (least squares
// over a +-0.5 s search in 5 ms steps), which removes the transport latency the median contains.
// Geometry: meters per tick of each wheel and the effective track are fitted by least squares
// from encoder increments against TRUE_POSE increments over 0.2 s windows.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mbot_lcm_msgs/mbot_encoder_t.hpp>
#include <mbot_lcm_msgs/mbot_imu_t.hpp>
#include <mbot_lcm_msgs/odometry_t.hpp>
#include <mbot_lcm_msgs/pose_xyt_t.hpp>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "common/bus_lcm.hpp"
#include "common/geometry.hpp"
#include "common/plot.hpp"
#include "mbot_firmware/core/odometry.hpp"
#include "tools/odometry_eval.hpp"

namespace mbot::tools {

namespace {
struct Timed {
  int64_t t;
  Pose2 p;
};
struct Enc {
  int64_t utime, ev;
  int64_t l, r;
};
struct Imu {
  int64_t utime;
  double gz;  // as logged
};

Pose2 interp(const std::vector<Timed>& v, int64_t t, bool& ok) {
  ok = false;
  if (v.empty() || t < v.front().t || t > v.back().t) return {};
  auto it =
      std::lower_bound(v.begin(), v.end(), t, [](const Timed& a, int64_t x) { return a.t < x; });
  if (it == v.begin()) return ok = true, it->p;
  auto a = it - 1;
  if (it->t - a->t > 200'000) return {};  // a gap in the ground truth
  ok = true;
  return interpolate(a->p, a->t, it->p, it->t, t);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}
}  // namespace

int run_odometry_eval(const std::string& log, const std::string& json_path,
                      const std::string& png_dir) {
  LogReader reader(log);
  std::vector<Enc> enc;
  std::vector<Imu> imu;
  std::vector<Timed> truth, lodo;
  std::vector<double> offsets;
  int bad = 0;
  while (auto ev = reader.next()) {
    if (ev->channel == "MBOT_ENCODERS") {
      if (auto m = decode_as<mbot_lcm_msgs::mbot_encoder_t>(*ev)) {
        enc.push_back({m->utime, ev->timestamp, m->leftticks, m->rightticks});
        offsets.push_back(static_cast<double>(ev->timestamp - m->utime));
      } else
        ++bad;
    } else if (ev->channel == "MBOT_IMU") {
      if (auto m = decode_as<mbot_lcm_msgs::mbot_imu_t>(*ev))
        imu.push_back({m->utime, m->gyro[2]});
      else
        ++bad;
    } else if (ev->channel == "TRUE_POSE") {
      if (auto m = decode_as<mbot_lcm_msgs::pose_xyt_t>(*ev))
        truth.push_back({m->utime, {m->x, m->y, m->theta}});
      else
        ++bad;
    } else if (ev->channel == "ODOMETRY") {
      if (auto m = decode_as<mbot_lcm_msgs::odometry_t>(*ev))
        lodo.push_back({m->utime, {m->x, m->y, m->theta}});
      else
        ++bad;
    }
  }
  if (enc.size() < 10 || truth.size() < 10)
    throw std::runtime_error(fmt::format("{}: needs MBOT_ENCODERS and TRUE_POSE (found {} and {})",
                                         log, enc.size(), truth.size()));
  if (imu.size() != enc.size())
    fmt::print("note: {} IMU vs {} encoder messages; using the latest IMU per tick\n", imu.size(),
               enc.size());
  std::sort(truth.begin(), truth.end(), [](auto& a, auto& b) { return a.t < b.t; });

  // Gyro units: the course firmware logs deg/s. Decide from the data: integrate both ways and
  // compare with the true heading change.
  double true_rot = 0;
  for (size_t i = 1; i < truth.size(); ++i)
    true_rot += std::abs(angle_diff(truth[i].p.theta, truth[i - 1].p.theta));
  double gyro_int = 0;
  for (size_t i = 1; i < imu.size(); ++i)
    gyro_int += std::abs(imu[i - 1].gz) * (imu[i].utime - imu[i - 1].utime) * 1e-6;
  const bool degrees = std::abs(gyro_int * kPi / 180 - true_rot) < std::abs(gyro_int - true_rot);
  const double gscale = degrees ? kPi / 180.0 : 1.0;

  // Clock offset robot -> log, then refined on yaw rate.
  const double coarse = median(offsets);
  double best_off = coarse, best_cost = INFINITY;
  for (double d = -500'000; d <= 500'000; d += 5'000) {
    double cost = 0;
    int n = 0;
    for (size_t i = 1; i < imu.size(); ++i) {
      const int64_t ta = imu[i - 1].utime + static_cast<int64_t>(coarse + d);
      const int64_t tb = imu[i].utime + static_cast<int64_t>(coarse + d);
      bool oa, ob;
      const Pose2 a = interp(truth, ta, oa), b = interp(truth, tb, ob);
      if (!oa || !ob) continue;
      const double w_true = angle_diff(b.theta, a.theta) / ((tb - ta) * 1e-6);
      const double e = imu[i - 1].gz * gscale - w_true;
      cost += e * e;
      ++n;
    }
    if (n > 50 && cost / n < best_cost) best_cost = cost / n, best_off = coarse + d;
  }
  const int64_t off = static_cast<int64_t>(best_off);

  // Geometry fit over 0.2 s windows.
  std::vector<double> A1, A2, B, dth_v, dl_v, dr_v;
  for (size_t i = 0, j = 0; i < enc.size(); i = j) {
    j = i + 1;
    while (j < enc.size() && enc[j].utime - enc[i].utime < 200'000) ++j;
    if (j >= enc.size()) break;
    bool oa, ob;
    const Pose2 a = interp(truth, enc[i].utime + off, oa),
                b = interp(truth, enc[j].utime + off, ob);
    if (!oa || !ob) continue;
    const Pose2 rel = relative(a, b);
    A1.push_back(enc[j].l - enc[i].l);
    A2.push_back(enc[j].r - enc[i].r);
    B.push_back(rel.x);
    dth_v.push_back(rel.theta);
  }
  // Robust least squares in two steps (straight runs alone cannot separate the two wheels):
  // (1) one scale k: ds = k * (dl + dr) / 2;  (2) dth = c1 * k (dr - dl) + c2 * k (dr + dl), so
  // track = 1 / c1 and the wheel mismatch eps = c2 / c1 (kl = k (1 - eps), kr = k (1 + eps)).
  // Each step drops the windows with residuals above 3x the median (mocap dropouts, slip).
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
  const double track = 1.0 / c1, eps = c2 / c1;
  const double kl = k * (1 - eps), kr = k * (1 + eps);
  const double nominal_r = 0.042;
  fmt::print("log: {}\n  clock offset robot->log: median {:.3f} s, refined on yaw rate {:.3f} s\n",
             log, coarse * 1e-6, best_off * 1e-6);
  fmt::print("  gyro units in the log: {}\n", degrees ? "deg/s" : "rad/s");
  fmt::print(
      "  geometry fit: left {:.4e} m/tick, right {:.4e} m/tick, track {:.4f} m "
      "(= {:.0f} / {:.0f} ticks per rev for a {:.3f} m wheel)\n",
      kl, kr, track, 2 * kPi * nominal_r / kl, 2 * kPi * nominal_r / kr, nominal_r);

  // Replay through the firmware odometry core.
  fw::RobotGeometry g;
  g.ticks_per_rev = 1000.0f;
  g.wheel_radius[0] = static_cast<float>(kl * 1000.0 / (2 * kPi));
  g.wheel_radius[1] = static_cast<float>(kr * 1000.0 / (2 * kPi));
  g.track = static_cast<float>(track);
  fw::OdometryOptions oo;
  fw::Odometry odo(g, oo);
  struct Row {
    int64_t t;
    Pose2 truth, e, f, l;
    bool have_l;
  };
  std::vector<Row> rows;
  size_t ii = 0;
  bool ok0;
  const Pose2 truth0 = interp(truth, enc.front().utime + off, ok0);
  if (!ok0) throw std::runtime_error("TRUE_POSE does not cover the start of the encoder data");
  std::sort(lodo.begin(), lodo.end(), [](auto& a, auto& b) { return a.t < b.t; });
  bool okl0;
  const Pose2 lodo0 = interp(lodo, enc.front().utime, okl0);
  for (size_t k = 0; k < enc.size(); ++k) {
    while (ii + 1 < imu.size() && imu[ii + 1].utime <= enc[k].utime) ++ii;
    const float gz = imu.empty() ? 0.0f : static_cast<float>(imu[ii].gz * gscale);
    if (k > 0) {
      const float dt = static_cast<float>((enc[k].utime - enc[k - 1].utime) * 1e-6);
      odo.update(static_cast<int32_t>(enc[k].l - enc[k - 1].l),
                 static_cast<int32_t>(enc[k].r - enc[k - 1].r), gz, !imu.empty(), dt);
    }
    bool ok, okl;
    const Pose2 tp = interp(truth, enc[k].utime + off, ok);
    if (!ok) continue;
    const Pose2 lp = interp(lodo, enc[k].utime, okl);
    Row r;
    r.t = enc[k].utime;
    r.truth = relative(truth0, tp);
    r.e = {odo.encoder_pose().x, odo.encoder_pose().y, odo.encoder_pose().theta};
    r.f = {odo.fused_pose().x, odo.fused_pose().y, odo.fused_pose().theta};
    r.l = okl && okl0 ? relative(lodo0, lp) : Pose2{};
    r.have_l = okl && okl0;
    rows.push_back(r);
  }
  auto errs = [&](int which) {
    double sp = 0, sh = 0;
    int n = 0;
    Pose2 last, lt;
    for (const auto& r : rows) {
      if (which == 2 && !r.have_l) continue;
      const Pose2& p = which == 0 ? r.e : which == 1 ? r.f : r.l;
      sp += distance(p, r.truth);
      sh += std::abs(angle_diff(p.theta, r.truth.theta));
      last = p, lt = r.truth;
      ++n;
    }
    n = std::max(n, 1);
    return nlohmann::json{{"final_pos_err_m", distance(last, lt)},
                          {"mean_pos_err_m", sp / n},
                          {"mean_heading_err_deg", sh / n * 180 / kPi}};
  };
  const auto je = errs(0), jf = errs(1), jl = errs(2);
  fmt::print("  {:<18} {:>10} {:>10} {:>12}\n", "", "final_m", "mean_m", "heading_deg");
  for (auto [n, j] : {std::pair{"encoder_odometry", je}, std::pair{"fused_odometry", jf},
                      std::pair{"log_odometry", jl}})
    fmt::print("  {:<18} {:>10.3f} {:>10.3f} {:>12.2f}\n", n, j["final_pos_err_m"].get<double>(),
               j["mean_pos_err_m"].get<double>(), j["mean_heading_err_deg"].get<double>());
  const double hf = jf["mean_heading_err_deg"], he = je["mean_heading_err_deg"],
               hlg = jl["mean_heading_err_deg"];
  const bool pass = hf < he && hf < hlg;
  nlohmann::json out = {
      {"log", log},
      {"encoder_odometry", je},
      {"fused_odometry", jf},
      {"log_odometry", jl},
      {"clock_offset_s", best_off * 1e-6},
      {"gyro_units", degrees ? "deg/s" : "rad/s"},
      {"geometry", {{"left_m_per_tick", kl}, {"right_m_per_tick", kr}, {"track_m", track}}},
      {"bad_messages", bad}};
  if (!json_path.empty()) {
    if (auto d = std::filesystem::path(json_path).parent_path(); !d.empty())
      std::filesystem::create_directories(d);
    std::ofstream(json_path) << out.dump(2) << "\n";
  }
  if (!png_dir.empty()) {
    std::filesystem::create_directories(png_dir);
    Plot p(fmt::format("odometry replay: {}", std::filesystem::path(log).filename().string()),
           "x [m]", "y [m]");
    std::vector<double> x[4], y[4];
    for (const auto& r : rows) {
      const Pose2* ps[4] = {&r.truth, &r.e, &r.f, &r.l};
      for (int k = 0; k < 4; ++k)
        if (k < 3 || r.have_l) x[k].push_back(ps[k]->x), y[k].push_back(ps[k]->y);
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
  fmt::print("odometry: {}\n", pass
                                   ? "fused heading error below encoder-only and the log's odometry"
                                   : "TARGET MISSED");
  return pass ? 0 : 1;
}

}  // namespace mbot::tools
