// CARMEN and relations readers, relation metric.
#include "slam/carmen.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "common/text_lines.hpp"

namespace mbot::slam {

CarmenLog read_carmen(const std::string& path, double fov_deg) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open CARMEN log", path));
  CarmenLog log;
  std::string line;
  int64_t lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    std::string kind;
    ss >> kind;
    if (kind != "FLASER") {
      ++log.other_lines;
      continue;
    }
    int n = 0;
    if (!(ss >> n) || n <= 0 || n > 10000) {
      if (log.first_bad.empty()) log.first_bad = fmt::format("line {}: bad beam count", lineno);
      ++log.bad_lines;
      continue;
    }
    CarmenScan cs;
    cs.scan.ranges.resize(n);
    bool ok = true;
    for (int i = 0; i < n && ok; ++i) ok = static_cast<bool>(ss >> cs.scan.ranges[i]);
    double x, y, th, ox, oy, oth, ts;
    std::string host;
    ok = ok && (ss >> x >> y >> th >> ox >> oy >> oth >> ts);
    if (!ok || !std::isfinite(ox) || !std::isfinite(oy) || !std::isfinite(oth) ||
        !std::isfinite(ts)) {
      if (log.first_bad.empty())
        log.first_bad = fmt::format("line {}: truncated or malformed FLASER", lineno);
      ++log.bad_lines;
      continue;
    }
    cs.timestamp = ts;
    cs.odom = {ox, oy, oth};
    cs.scan.utime = static_cast<int64_t>(std::llround(ts * 1e6));
    cs.scan.thetas.resize(n);
    const double step = fov_deg / n * kPi / 180.0;
    const double first = -0.5 * fov_deg * kPi / 180.0;  // the fan is centered straight ahead
    for (int i = 0; i < n; ++i) cs.scan.thetas[i] = static_cast<float>(-(first + i * step));
    log.scans.push_back(std::move(cs));
  }
  return log;
}

RelationsFile read_relations(const std::string& path) {
  RelationsFile f;
  for_each_line(path, "relations file", [&](const std::string& line) {
    if (line[0] == '#') return;
    std::istringstream ss(line);
    double t1, t2, x, y, z, roll, pitch, yaw;
    if ((ss >> t1 >> t2 >> x >> y >> z >> roll >> pitch >> yaw) &&
        std::isfinite(t1 + t2 + x + y + yaw))
      f.relations.push_back({t1, t2, {x, y, yaw}});
    else
      ++f.bad_lines;
  });
  return f;
}

TrajectoryFile read_trajectory(const std::string& path) {
  TrajectoryFile f;
  for_each_line(path, "trajectory", [&](const std::string& line) {
    if (line[0] == '#') return;
    std::istringstream ss(line);
    double t, x, y, th;
    if (!(ss >> t >> x >> y >> th) || !std::isfinite(t + x + y + th)) {
      ++f.bad_lines;
      return;
    }
    if (t > 1e12) t *= 1e-6;  // utime in microseconds
    f.poses.push_back({t, {x, y, th}});
  });
  return f;
}

RelationErrors evaluate_relations(const std::vector<TimedPoseD>& traj,
                                  const std::vector<Relation>& rel, double tol) {
  RelationErrors e;
  std::vector<TimedPoseD> sorted = traj;
  std::sort(sorted.begin(), sorted.end(), [](auto& a, auto& b) { return a.t < b.t; });
  auto find = [&](double t, Pose2& out) {
    auto it = std::lower_bound(sorted.begin(), sorted.end(), t,
                               [](const TimedPoseD& a, double x) { return a.t < x; });
    double best = 1e9;
    for (auto j : {it, it == sorted.begin() ? it : it - 1}) {
      if (j == sorted.end()) continue;
      if (std::abs(j->t - t) < best) best = std::abs(j->t - t), out = j->pose;
    }
    return best <= tol;
  };
  std::vector<double> tr, ro;
  for (const auto& r : rel) {
    Pose2 a, b;
    if (!find(r.t1, a) || !find(r.t2, b)) {
      ++e.unmatched;
      continue;
    }
    const Pose2 est = relative(a, b);
    const Pose2 err = relative(r.delta, est);
    tr.push_back(std::hypot(err.x, err.y));
    ro.push_back(std::abs(err.theta));
  }
  e.used = static_cast<int>(tr.size());
  auto stats = [](const std::vector<double>& v, double& mean, double& sd, double& mx, bool square) {
    if (v.empty()) return;
    double s = 0, s2 = 0;
    mx = 0;
    for (double x : v) {
      const double y = square ? x * x : x;
      s += y, s2 += y * y, mx = std::max(mx, y);
    }
    mean = s / v.size();
    sd = std::sqrt(std::max(0.0, s2 / v.size() - mean * mean));
  };
  stats(tr, e.trans_mean, e.trans_std, e.trans_max, false);
  stats(tr, e.trans2_mean, e.trans2_std, e.trans2_max, true);
  std::vector<double> rodeg;
  for (double x : ro) rodeg.push_back(x * 180 / kPi);
  stats(rodeg, e.rot_mean_deg, e.rot_std_deg, e.rot_max_deg, false);
  stats(rodeg, e.rot2_mean, e.rot2_std, e.rot2_max, true);
  return e;
}

}  // namespace mbot::slam
