// Replay outputs and error report (see replay_report.hpp).
#include "slam/replay_report.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>

#include "common/plot.hpp"
#include "common/trajectory.hpp"
#include "slam/trajectory_error.hpp"

namespace mbot::slam {

namespace {
void crop_to_known(Plot& p, const OccupancyGrid& g) {
  int x0 = g.width, x1 = 0, y0 = g.height, y1 = 0;
  for (int cy = 0; cy < g.height; ++cy)
    for (int cx = 0; cx < g.width; ++cx)
      if (g.at(cx, cy) != 0)
        x0 = std::min(x0, cx), x1 = std::max(x1, cx), y0 = std::min(y0, cy), y1 = std::max(y1, cy);
  if (x1 > x0 && y1 > y0) {
    p.set_xrange(g.origin_x + (x0 - 5) * g.resolution, g.origin_x + (x1 + 5) * g.resolution);
    p.set_yrange(g.origin_y + (y0 - 5) * g.resolution, g.origin_y + (y1 + 5) * g.resolution);
  }
}

void print_row(const char* n, const TrajectoryError& s) {
  fmt::print("  {:<10} {:>6} | {:8.4f} {:8.4f} {:8.4f} {:8.4f} | {:8.3f} {:8.3f} {:8.3f} {:8.3f}\n",
             n, s.n, s.pos_rms_m, s.pos_max_m, s.pos_min_m, s.pos_std_m, s.heading_rms_deg,
             s.heading_max_deg, s.heading_min_deg, s.heading_std_deg);
}
}  // namespace

void write_replay_outputs(const Slam& slam, const std::string& dir, const SensorLog& log,
                          const ReplayResult& r) {
  std::filesystem::create_directories(dir);
  write_course_map(slam.map(), dir + "/map.map");
  write_map_server(slam.map(), dir + "/map.pgm", dir + "/map.yaml");
  std::ofstream tf(dir + "/trajectory.txt");
  for (const auto& l : r.lines) tf << l << "\n";
  Plot p("SLAM map and trajectory", "x [m]", "y [m]");
  p.background(slam.map());
  std::vector<double> x, y;
  for (const auto& s : r.trajectory) x.push_back(s.pose.x), y.push_back(s.pose.y);
  Pose2 t0;
  if (!log.truth.empty() && !r.trajectory.empty() &&
      pose_at(log.truth, r.trajectory.front().utime + log.clock_offset, t0, 300'000)) {
    // truth drawn in the SLAM frame (aligned at the first pose)
    std::vector<double> tx, ty;
    for (const auto& t : log.truth) {
      const Pose2 q = compose(r.trajectory.front().pose, relative(t0, t.pose));
      tx.push_back(q.x), ty.push_back(q.y);
    }
    p.add_line(tx, ty, colors::kGreen, "TRUE_POSE");
  }
  p.add_line(x, y, colors::kRed, "SLAM");
  crop_to_known(p, slam.map());
  p.save(dir + "/map.png", 1000, 1000);
}

nlohmann::json report_replay(const Slam& slam, const SensorLog& log, const ReplayResult& r,
                             double wall) {
  const auto& st = slam.scan_stats();
  fmt::print(
      "{} scans ({} processed) in {:.1f} s; beams dropped: {} non-finite, {} non-positive, {} "
      "too short\n",
      slam.scans_seen(), slam.scans_processed(), wall, st.nonfinite, st.nonpositive, st.too_short);
  nlohmann::json j = {
      {"scans", slam.scans_seen()}, {"processed", slam.scans_processed()}, {"wall_s", wall}};
  if (const auto* g = slam.graph()) {
    const auto& gs = g->stats();
    fmt::print(
        "pose graph: {} nodes, {} submaps; loop closures: {} tried, {} accepted, {} ambiguous "
        "and {} through walls (refused), {} unconfirmed, {} taken out by the optimization; {} optimizations, {} "
        "moved the map\n",
        gs.nodes, gs.submaps, gs.closures_tried, gs.closures_accepted, gs.closures_ambiguous,
        gs.closures_through_walls, gs.closures_unconfirmed, gs.closures_rejected, gs.optimizations, gs.corrections);
    j["graph"] = {{"nodes", gs.nodes},
                  {"submaps", gs.submaps},
                  {"closures_tried", gs.closures_tried},
                  {"closures_accepted", gs.closures_accepted},
                  {"closures_ambiguous", gs.closures_ambiguous},
                  {"closures_through_walls", gs.closures_through_walls},
                  {"closures_unconfirmed", gs.closures_unconfirmed},
                  {"closures_rejected", gs.closures_rejected},
                  {"optimizations", gs.optimizations},
                  {"corrections", gs.corrections}};
  }
  if (log.truth.empty()) return j;
  const auto e = trajectory_error(r.trajectory, log.truth, log.clock_offset);
  const auto l = trajectory_error(log.log_slam, log.truth, log.clock_offset);
  fmt::print(
      "error vs TRUE_POSE (clock offset {:.3f} s, frames aligned by the best-fit rigid "
      "transform{}):\n",
      log.clock_offset * 1e-6,
      e.rotation_from_headings ? "; the robot hardly moves, so its rotation from the headings"
                               : "");
  fmt::print("  {:<10} {:>6} | {:>8} {:>8} {:>8} {:>8} | {:>8} {:>8} {:>8} {:>8}\n", "", "n",
             "pos_rms", "pos_max", "pos_min", "pos_std", "hd_rms", "hd_max", "hd_min", "hd_std");
  print_row("ours", e);
  if (l.n) print_row("log SLAM", l);
  j["ours"] = e;
  if (l.n) j["log_slam"] = l;
  return j;
}

}  // namespace mbot::slam
