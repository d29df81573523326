// slam_replay (./mbot slam): replays an LCM log (--log) or a CARMEN log (--carmen) through the SLAM
// library as fast as it can, with time taken from the log, and writes DIR/map.map, map.pgm +
// map.yaml, map.png (map, trajectory, ground truth), trajectory.txt. With TRUE_POSE in the log it
// prints the error statistics of our poses and of the log's own SLAM_POSE side by side.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mbot_lcm_msgs/lidar_t.hpp>
#include <mbot_lcm_msgs/mbot_imu_t.hpp>
#include <mbot_lcm_msgs/odometry_t.hpp>
#include <mbot_lcm_msgs/pose_xyt_t.hpp>
#include <nlohmann/json.hpp>

#include "common/bus_lcm.hpp"
#include "common/clock_align.hpp"
#include "common/plot.hpp"
#include "slam/carmen.hpp"
#include "slam/slam.hpp"
#include "slam/slam_lcm.hpp"

using namespace mbot;
using namespace mbot::slam;

namespace {

struct Timed {
  int64_t t;
  Pose2 p;
};

bool interp(const std::vector<Timed>& v, int64_t t, Pose2& out) {
  if (v.empty() || t < v.front().t || t > v.back().t) return false;
  auto it =
      std::lower_bound(v.begin(), v.end(), t, [](const Timed& a, int64_t x) { return a.t < x; });
  if (it == v.begin()) return out = it->p, true;
  auto a = it - 1;
  if (it->t - a->t > 300'000) return false;
  out = interpolate(a->p, a->t, it->p, it->t, t);
  return true;
}

struct ErrStats {
  int n = 0;
  double pos_rms = 0, pos_max = 0, pos_min = 0, pos_std = 0, hd_rms = 0, hd_max = 0, hd_min = 0,
         hd_std = 0;
  bool rotation_from_headings = false;
};

ErrStats errors(const std::vector<Timed>& est, const std::vector<Timed>& truth, int64_t offset) {
  // SLAM runs in its own frame: align it to the ground truth by the rigid 2D transform that best
  // fits the positions (least squares, as the ATE of Sturm et al. 2012), then compare.
  ErrStats e;
  std::vector<std::pair<Pose2, Pose2>> pairs;
  for (const auto& s : est) {
    Pose2 tp;
    if (interp(truth, s.t + offset, tp)) pairs.push_back({s.p, tp});
  }
  if (pairs.size() < 2) return e;
  double mex = 0, mey = 0, mtx = 0, mty = 0;
  for (const auto& [a, b] : pairs) mex += a.x, mey += a.y, mtx += b.x, mty += b.y;
  const double n = static_cast<double>(pairs.size());
  mex /= n, mey /= n, mtx /= n, mty /= n;
  double sxx = 0, sxy = 0, spread2 = 0;
  for (const auto& [a, b] : pairs) {
    const double ax = a.x - mex, ay = a.y - mey, bx = b.x - mtx, by = b.y - mty;
    sxx += ax * bx + ay * by;
    sxy += ax * by - ay * bx;
    spread2 += bx * bx + by * by;
  }
  double rot = std::atan2(sxy, sxx);
  // A robot that (nearly) stands still does not fix the rotation through its positions: take it
  // from the headings (their circular mean difference) instead.
  if (spread2 / n < 0.1 * 0.1) {
    double cs = 0, sn = 0;
    for (const auto& [a, b] : pairs)
      cs += std::cos(b.theta - a.theta), sn += std::sin(b.theta - a.theta);
    rot = std::atan2(sn, cs);
    e.rotation_from_headings = true;
  }
  const double c = std::cos(rot), s = std::sin(rot);
  std::vector<double> pe, he;
  for (const auto& [a, b] : pairs) {
    const double x = mtx + c * (a.x - mex) - s * (a.y - mey),
                 y = mty + s * (a.x - mex) + c * (a.y - mey);
    pe.push_back(std::hypot(x - b.x, y - b.y));
    he.push_back(std::abs(angle_diff(a.theta + rot, b.theta)) * 180 / kPi);
  }
  auto st = [](const std::vector<double>& v, double& rms, double& mx, double& mn, double& sd) {
    if (v.empty()) return;
    double sum = 0, s2 = 0;
    mx = 0, mn = 1e300;
    for (double x : v) sum += x, s2 += x * x, mx = std::max(mx, x), mn = std::min(mn, x);
    rms = std::sqrt(s2 / v.size());
    const double mean = sum / v.size();
    sd = std::sqrt(std::max(0.0, s2 / v.size() - mean * mean));
  };
  e.n = static_cast<int>(pe.size());
  st(pe, e.pos_rms, e.pos_max, e.pos_min, e.pos_std);
  st(he, e.hd_rms, e.hd_max, e.hd_min, e.hd_std);
  return e;
}

void progress(double frac, const std::string& what) {
  static int last = -1;
  const int pct = static_cast<int>(frac * 100);
  if (pct == last) return;
  last = pct;
  const int bar = pct / 4;
  std::fprintf(stderr, "\r%s [%-25s] %3d%%", what.c_str(), std::string(bar, '#').c_str(), pct);
  if (pct >= 100) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

void write_outputs(const Slam& slam, const std::string& dir, const std::vector<Timed>& traj,
                   const std::vector<Timed>& truth, int64_t offset,
                   const std::vector<std::string>& traj_lines) {
  std::filesystem::create_directories(dir);
  write_course_map(slam.map(), dir + "/map.map");
  write_map_server(slam.map(), dir + "/map.pgm", dir + "/map.yaml");
  std::ofstream tf(dir + "/trajectory.txt");
  for (const auto& l : traj_lines) tf << l << "\n";
  Plot p("SLAM map and trajectory", "x [m]", "y [m]");
  p.background(slam.map());
  std::vector<double> x, y;
  for (const auto& s : traj) x.push_back(s.p.x), y.push_back(s.p.y);
  if (!truth.empty() && !traj.empty()) {
    // truth drawn in the SLAM frame (aligned at the first pose)
    Pose2 t0;
    if (interp(truth, traj.front().t + offset, t0)) {
      std::vector<double> tx, ty;
      for (const auto& t : truth) {
        const Pose2 q = compose(traj.front().p, relative(t0, t.p));
        tx.push_back(q.x), ty.push_back(q.y);
      }
      p.add_line(tx, ty, colors::kGreen, "TRUE_POSE");
    }
  }
  p.add_line(x, y, colors::kRed, "SLAM");
  // crop to the known part of the map
  const auto& g = slam.map();
  int x0 = g.width, x1 = 0, y0 = g.height, y1 = 0;
  for (int cy = 0; cy < g.height; ++cy)
    for (int cx = 0; cx < g.width; ++cx)
      if (g.at(cx, cy) != 0)
        x0 = std::min(x0, cx), x1 = std::max(x1, cx), y0 = std::min(y0, cy), y1 = std::max(y1, cy);
  if (x1 > x0 && y1 > y0) {
    p.set_xrange(g.origin_x + (x0 - 5) * g.resolution, g.origin_x + (x1 + 5) * g.resolution);
    p.set_yrange(g.origin_y + (y0 - 5) * g.resolution, g.origin_y + (y1 + 5) * g.resolution);
  }
  p.save(dir + "/map.png", 1000, 1000);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"replay a log through SLAM"};
  std::string log, carmen, mode_s = "full", map_path, out = "out/slam", json_path;
  std::vector<std::string> overrides;
  SlamOptions o;
  int particles = 300;
  app.add_option("--log", log, "LCM log");
  app.add_option("--carmen", carmen, "CARMEN .clf log");
  app.add_option("--mode", mode_s, "full, mapping or localization")
      ->check(CLI::IsMember({"full", "mapping", "localization"}));
  app.add_option("--map", map_path, "map for localization (.map or .yaml)");
  app.add_option("--particles", particles, "particle count")->check(CLI::Range(1, 1000000));
  app.add_option("--channel", overrides, "channel override NAME=CHANNEL, e.g. LIDAR=RPLIDAR_LASER");
  app.add_option("--out", out, "output directory");
  app.add_option("--json", json_path, "error statistics as JSON");
  app.add_option("--seed", o.seed, "random seed");
  mbot::slam::add_slam_model_options(app, o);
  app.add_option("--beam-correlation", o.pf.beam_correlation, "beams per independent measurement");
  app.add_option("--update-min-xy", o.update_min_xy,
                 "process a scan after this much translation (m)");
  app.add_option("--update-min-theta", o.update_min_theta, "... or rotation (rad)");
  double fov_deg = 180.0;
  app.add_option("--fov-deg", fov_deg,
                 "CARMEN: angular span of a FLASER scan, centered ahead (degrees)")
      ->check(CLI::Range(1.0, 360.0));
  app.add_option("--window-xy", o.matcher.window_xy, "scan matcher search half-width (m)");
  app.add_option("--window-theta", o.matcher.window_theta, "scan matcher search half-width (rad)");
  bool no_match = false, global = false;
  std::string sensor = "field", beam_times = "auto";
  app.add_option(
         "--beam-times", beam_times,
         "per-beam times: log (as logged), auto (spread beams over the scan period when the log's "
         "times[] span almost nothing, as the course driver's do), start/end (spread, utime = "
         "first/last beam)")
      ->check(CLI::IsMember({"log", "auto", "start", "end"}));
  app.add_flag("--no-scan-matching", no_match, "plain odometry proposal");
  app.add_flag("--global", global, "global localization (particles over the free space)");
  app.add_option("--sensor", sensor, "field or endcell")
      ->check(CLI::IsMember({"field", "endcell"}));
  CLI11_PARSE(app, argc, argv);
  try {
    if (log.empty() == carmen.empty())
      throw std::invalid_argument("give exactly one of --log or --carmen");
    o.mode = parse_mode(mode_s);
    o.pf.particles = particles;
    o.scan_matching = !no_match;
    o.global_localization = global;
    o.pf.sensor = sensor == "endcell" ? SensorModel::kEndCell : SensorModel::kLikelihoodField;
    o.pf.max_range = o.mapper.max_range;
    if (!map_path.empty()) {
      const auto m = read_map(map_path);
      o.resolution = m.resolution;
    } else if (o.mode == Mode::kLocalization) {
      throw std::invalid_argument("--mode localization needs --map");
    }
    const auto wall0 = std::chrono::steady_clock::now();
    std::vector<Timed> traj, truth, log_slam;
    std::vector<std::string> lines;
    int64_t offset = 0;
    std::optional<Slam> slam;
    if (!carmen.empty()) {
      o.angle_sign = -1.0;  // the reader converts to the course convention
      if (!app.count("--max-range")) o.mapper.max_range = o.pf.max_range = 20.0;
      o.map_size_x = o.map_size_y = 100.0;
      o.map_origin_x = o.map_origin_y = -50.0;
      o.field_window = 30.0;
      o.field_rebuild_every = 5;
      o.field_rebuild_dist = 1.0;
      if (!app.count("--window-xy")) o.matcher.window_xy = 0.12, o.matcher.step_xy = 0.03;
      if (!app.count("--window-theta"))
        o.matcher.window_theta = 0.10, o.matcher.step_theta = 0.0175;
      if (!app.count("--update-min-xy")) o.update_min_xy = 0.05;
      if (!app.count("--update-min-theta")) o.update_min_theta = 0.03;
      // CARMEN-era odometry is far worse than an MBot's: a loose motion prior (measured on Intel)
      if (!app.count("--prior-xy")) o.matcher.prior_xy = 0.05;
      if (!app.count("--prior-xy-per-m")) o.matcher.prior_xy_per_m = 0.2;
      if (!app.count("--prior-theta")) o.matcher.prior_theta = 0.03;
      if (!app.count("--prior-theta-per-rad")) o.matcher.prior_theta_per_rad = 0.2;
      const auto c = read_carmen(carmen, fov_deg);
      if (c.scans.empty()) throw std::runtime_error(fmt::format("{}: no FLASER scans", carmen));
      if (c.bad_lines)
        fmt::print(stderr, "{}: skipped {} malformed FLASER lines (first: {})\n", carmen,
                   c.bad_lines, c.first_bad);
      slam.emplace(o);
      for (size_t i = 0; i < c.scans.size(); ++i) {
        const auto& s = c.scans[i];
        slam->add_odometry(s.scan.utime, s.odom);
        const auto u = slam->add_scan(s.scan);
        traj.push_back({s.scan.utime, u.pose});
        lines.push_back(fmt::format("{:.6f} {:.6f} {:.6f} {:.6f}", s.timestamp, u.pose.x, u.pose.y,
                                    u.pose.theta));
        if (i % 50 == 0 || i + 1 == c.scans.size())
          progress(static_cast<double>(i + 1) / c.scans.size(), "slam");
      }
    } else {
      const ChannelNames name(overrides,
                              {"LIDAR", "MBOT_IMU", "ODOMETRY", "SLAM_POSE", "TRUE_POSE"});
      if (!map_path.empty()) {
        const auto m = read_map(map_path);
        o.map_size_x = m.size_x(), o.map_size_y = m.size_y(), o.map_origin_x = m.origin_x,
        o.map_origin_y = m.origin_y;
      }
      // first pass: ground truth, clock offset, and the start pose for localization
      std::vector<double> offs, truth_offs;
      std::vector<HeadingSample> odo_h, truth_h, gyro;
      {
        LogReader r(log);
        while (auto ev = r.next()) {
          if (ev->channel == name("TRUE_POSE")) {
            if (auto m = decode_as<mbot_lcm_msgs::pose_xyt_t>(*ev)) {
              truth.push_back({m->utime, {m->x, m->y, m->theta}});
              truth_offs.push_back(static_cast<double>(ev->timestamp - m->utime));
            }
          } else if (ev->channel == name("ODOMETRY")) {
            if (auto m = decode_as<mbot_lcm_msgs::odometry_t>(*ev)) {
              offs.push_back(static_cast<double>(ev->timestamp - m->utime));
              odo_h.push_back({m->utime, m->theta});
            }
          } else if (ev->channel == name("MBOT_IMU")) {
            if (auto m = decode_as<mbot_lcm_msgs::mbot_imu_t>(*ev))
              gyro.push_back({m->utime, m->gyro[2]});
          } else if (ev->channel == name("SLAM_POSE")) {
            if (auto m = decode_as<mbot_lcm_msgs::pose_xyt_t>(*ev))
              log_slam.push_back({m->utime, {m->x, m->y, m->theta}});
          }
        }
      }
      std::sort(truth.begin(), truth.end(), [](auto& a, auto& b) { return a.t < b.t; });
      // robot clock -> TRUE_POSE clock: the difference of the two channels' median
      // (log time - utime); zero when both share a clock (our simulator), ~0.16 s in course logs.
      auto median = [](std::vector<double> v) {
        if (v.empty()) return 0.0;
        std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
        return v[v.size() / 2];
      };
      if (!offs.empty()) offset = static_cast<int64_t>(median(offs) - median(truth_offs));
      // The median contains the transport latency; match odometry's yaw rate to TRUE_POSE's.
      for (const auto& t : truth) truth_h.push_back({t.t, t.p.theta});
      std::sort(odo_h.begin(), odo_h.end(), [](auto& a, auto& b) { return a.utime < b.utime; });
      // Prefer the gyro (it sees the rotation when it happens); its unit (deg/s in the course logs,
      // rad/s in ours) is decided by comparing the integrated rotation with TRUE_POSE's.
      if (gyro.size() > 20 && truth.size() > 20) {
        double gi = 0, ti = 0;
        for (size_t i = 1; i < gyro.size(); ++i)
          gi += std::abs(gyro[i - 1].theta) * (gyro[i].utime - gyro[i - 1].utime) * 1e-6;
        for (size_t i = 1; i < truth.size(); ++i)
          ti += std::abs(angle_diff(truth[i].p.theta, truth[i - 1].p.theta));
        const double scale = std::abs(gi * kPi / 180 - ti) < std::abs(gi - ti) ? kPi / 180 : 1.0;
        std::vector<HeadingSample> gh;
        double h = 0;
        for (size_t i = 0; i < gyro.size(); ++i) {
          if (i) h += gyro[i - 1].theta * scale * (gyro[i].utime - gyro[i - 1].utime) * 1e-6;
          gh.push_back({gyro[i].utime, wrap_angle(h)});
        }
        odo_h = gh;
      }
      if (!truth.empty()) offset = refine_clock_offset(odo_h, truth_h, offset);
      if (o.mode == Mode::kLocalization && !truth.empty() && !global)
        o.initial_pose = truth.front().p;
      slam.emplace(o);
      if (!map_path.empty()) slam->set_map(read_map(map_path));
      LogReader r(log);
      std::FILE* fp = nullptr;
      (void)fp;
      const auto fsize = std::filesystem::file_size(log);
      int64_t bad = 0, events = 0;
      std::vector<LaserScan> pending;
      int64_t last_scan_utime = -1;
      lcm::LogFile* raw = nullptr;
      (void)raw;
      std::ifstream probe(log, std::ios::binary);
      auto handle_scan = [&](const LaserScan& s) {
        std::optional<Pose2> given;
        const int64_t tref = s.times.empty() ? s.utime : s.times.back();
        if (o.mode == Mode::kMapping) {
          Pose2 tp;
          if (!interp(truth, tref + offset, tp)) return;
          given = tp;
        }
        const auto u = slam->add_scan(s, given);
        traj.push_back({u.utime, u.pose});
        lines.push_back(
            fmt::format("{} {:.6f} {:.6f} {:.6f}", u.utime, u.pose.x, u.pose.y, u.pose.theta));
      };
      while (auto ev = r.next()) {
        ++events;
        if (ev->channel == name("ODOMETRY")) {
          if (auto m = decode_as<mbot_lcm_msgs::odometry_t>(*ev))
            slam->add_odometry(m->utime, {m->x, m->y, m->theta});
          else
            ++bad;
        } else if (ev->channel == name("LIDAR")) {
          if (auto m = decode_as<mbot_lcm_msgs::lidar_t>(*ev)) {
            LaserScan sc = from_lcm(*m);
            // The RPLidar takes a whole revolution per scan; the course driver stamps every beam
            // within ~0.2 ms. Spread the beams over the measured scan period so the moving-scan
            // correction can undo the distortion of turning while scanning.
            const int64_t period = last_scan_utime > 0 ? m->utime - last_scan_utime : 0;
            last_scan_utime = m->utime;
            const bool tiny =
                sc.times.size() < 2 || (sc.times.back() - sc.times.front()) < period / 10;
            if (beam_times != "log" && period > 0 && period < 1'000'000 &&
                (beam_times != "auto" || tiny) && !sc.ranges.empty()) {
              const int64_t n = static_cast<int64_t>(sc.ranges.size());
              const int64_t t0 = beam_times == "start" ? m->utime : m->utime - period;
              sc.times.resize(n);
              for (int64_t i = 0; i < n; ++i) sc.times[i] = t0 + period * i / n;
              if (beam_times == "auto") sc.times.assign(sc.times.begin(), sc.times.end());
            }
            pending.push_back(std::move(sc));
          } else {
            ++bad;
          }
        }
        while (!pending.empty() && slam->odometry_covers(pending.front())) {
          handle_scan(pending.front());
          pending.erase(pending.begin());
        }
        if (events % 200 == 0)
          progress(std::min(1.0, static_cast<double>(events * 400) / fsize), "slam");
      }
      for (const auto& s : pending) handle_scan(s);
      progress(1.0, "slam");
      if (bad) fmt::print(stderr, "skipped {} undecodable messages\n", bad);
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    const auto& st = slam->scan_stats();
    fmt::print(
        "{} scans ({} processed) in {:.1f} s; beams dropped: {} non-finite, {} non-positive, {} "
        "too short\n",
        slam->scans_seen(), slam->scans_processed(), wall, st.nonfinite, st.nonpositive,
        st.too_short);
    write_outputs(*slam, out, traj, truth, offset, lines);
    fmt::print("wrote {}/map.map, map.pgm, map.yaml, map.png, trajectory.txt\n", out);
    nlohmann::json j = {
        {"scans", slam->scans_seen()}, {"processed", slam->scans_processed()}, {"wall_s", wall}};
    if (!truth.empty()) {
      const auto e = errors(traj, truth, offset);
      const auto l = errors(log_slam, truth, offset);
      fmt::print(
          "error vs TRUE_POSE (clock offset {:.3f} s, frames aligned by the best-fit rigid "
          "transform{}):\n",
          offset * 1e-6,
          e.rotation_from_headings ? "; the robot hardly moves, so its rotation from the headings"
                                   : "");
      fmt::print("  {:<10} {:>6} | {:>8} {:>8} {:>8} {:>8} | {:>8} {:>8} {:>8} {:>8}\n", "", "n",
                 "pos_rms", "pos_max", "pos_min", "pos_std", "hd_rms", "hd_max", "hd_min",
                 "hd_std");
      auto row = [](const char* n, const ErrStats& s) {
        fmt::print(
            "  {:<10} {:>6} | {:8.4f} {:8.4f} {:8.4f} {:8.4f} | {:8.3f} {:8.3f} {:8.3f} {:8.3f}\n",
            n, s.n, s.pos_rms, s.pos_max, s.pos_min, s.pos_std, s.hd_rms, s.hd_max, s.hd_min,
            s.hd_std);
      };
      row("ours", e);
      if (l.n) row("log SLAM", l);
      auto js = [](const ErrStats& s) {
        return nlohmann::json{{"n", s.n},
                              {"pos_rms_m", s.pos_rms},
                              {"pos_max_m", s.pos_max},
                              {"pos_min_m", s.pos_min},
                              {"pos_std_m", s.pos_std},
                              {"heading_rms_deg", s.hd_rms},
                              {"heading_max_deg", s.hd_max},
                              {"heading_min_deg", s.hd_min},
                              {"heading_std_deg", s.hd_std}};
      };
      j["ours"] = js(e);
      if (l.n) j["log_slam"] = js(l);
    }
    if (!json_path.empty()) std::ofstream(json_path) << j.dump(2) << "\n";
  } catch (const std::exception& e) {
    std::cerr << "slam: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
