// The mission monitor's record and report (see mission.hpp).
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common/json_text.hpp"
#include "common/plot.hpp"
#include "planning/exploration.hpp"
#include "planning/mission.hpp"

namespace mbot::planning {

void MissionRecord::on_truth(int64_t utime, const Pose2& p) {
  stops_.on_truth(utime, p);
  if (!truth_start_) truth_start_ = p;
  if (truth_last_) distance_m_ += distance(*truth_last_, p);
  truth_last_ = p;
  if (tx_.empty() || std::hypot(tx_.back() - p.x, ty_.back() - p.y) > 0.02)
    tx_.push_back(p.x), ty_.push_back(p.y);
}

void MissionRecord::on_slam_pose(const Pose2& p) {
  const Pose2 w = compose(world_.start, p);  // start frame -> world
  if (sx_.empty() || std::hypot(sx_.back() - w.x, sy_.back() - w.y) > 0.02)
    sx_.push_back(w.x), sy_.push_back(w.y);
}

bool MissionRecord::on_state(int state) {
  const bool changed = state != state_;
  state_ = state;
  return changed;
}

void MissionRecord::on_frontiers(double t, const std::vector<std::pair<double, double>>& goals) {
  Frontiers r{t, {}};
  for (auto [x, y] : goals) {
    const Pose2 w = compose(world_.start, Pose2{x, y, 0});
    r.pts.push_back({w.x, w.y});
  }
  if (!r.pts.empty()) frontiers_.push_back(std::move(r));
}

void MissionRecord::on_message(double t, const std::string& m) {
  if (!m.empty()) messages_.push_back(fmt::format("{:.1f}: {}", t, m));
}

bool MissionRecord::done() const {
  return state_ == static_cast<int>(ExploreState::kCompleted) ||
         state_ == static_cast<int>(ExploreState::kFailed);
}

std::string MissionRecord::state_name() const {
  return state_ < 0 ? "no status" : planning::state_name(static_cast<ExploreState>(state_));
}

double MissionRecord::home_err_m() const {
  return truth_start_ && truth_last_ ? distance(*truth_start_, *truth_last_) : -1.0;
}

double MissionRecord::coverage(const MissionOptions& o) const {
  return map_ ? explored_coverage(world_.map, world_.start, *map_, o.coverage_robot_radius) : 0.0;
}

bool MissionRecord::success(const MissionOptions& o) const {
  const double e = home_err_m();
  return state_ == static_cast<int>(ExploreState::kCompleted) && e >= 0 && e <= o.success_radius &&
         collisions_ == 0;
}

void MissionRecord::write(const std::string& dir, const MissionOptions& o,
                          const std::string& stopped_because, double wall_time_s) const {
  std::filesystem::create_directories(dir);
  const Unexplored missed =
      map_ ? unexplored_cells(world_.map, world_.start, *map_, o.coverage_robot_radius)
           : Unexplored{};
  const double cov = missed.coverage(), home = home_err_m(), t_end = std::max(1.0, now_ * 1e-6);
  const std::string st = state_name();
  Plot pm(fmt::format("demo: exploration of '{}': {}, {:.0f} s, coverage {:.1f}%, home error "
                      "{:.3f} m, {} collisions",
                      world_.name, st, now_ * 1e-6, 100 * cov, home, collisions_),
          "x [m]", "y [m]");
  pm.background(map_ ? sim::start_frame_map_in_world(world_, *map_) : world_.map);
  pm.add_line(tx_, ty_, colors::kBlue, "true path (TRUE_POSE)");
  pm.add_line(sx_, sy_, colors::kOrange, "SLAM_POSE", true);
  add_unexplored(pm, missed);
  if (truth_start_)
    pm.add({{truth_start_->x}, {truth_start_->y}, colors::kGreen, "start", 2, false, true});
  pm.save(dir + "/map.png", 900, 900);

  Plot pf(fmt::format("reachable frontier goals over time ('{}')", world_.name), "x [m]", "y [m]");
  if (map_) pf.background(sim::start_frame_map_in_world(world_, *map_));
  const Color phase_colors[4] = {colors::kGreen, colors::kCyan, colors::kOrange, colors::kRed};
  for (int ph = 0; ph < 4; ++ph) {
    Series s;
    s.lines = false;
    s.color = phase_colors[ph];
    s.label = fmt::format("t {:.0f}-{:.0f} s", ph * t_end / 4, (ph + 1) * t_end / 4);
    for (const auto& r : frontiers_)
      if (static_cast<int>(4 * r.t / t_end) == ph || (ph == 3 && r.t >= t_end))
        for (auto [x, y] : r.pts) s.x.push_back(x), s.y.push_back(y);
    pf.add(std::move(s));
  }
  pf.add_line(tx_, ty_, colors::kBlue, "true path");
  Plot pc("reachable frontiers", "t [s]", "count");
  std::vector<double> ct, cn;
  for (const auto& r : frontiers_)
    ct.push_back(r.t), cn.push_back(static_cast<double>(r.pts.size()));
  pc.add({ct, cn, colors::kPurple, "frontiers", 2, false, true});
  save_grid({pf, pc}, 2, dir + "/frontiers.png", 800, 700);
  std::ofstream csv(dir + "/frontiers.csv");
  csv << "t_s,count,x,y\n";
  for (const auto& r : frontiers_)
    for (auto [x, y] : r.pts)
      csv << fmt::format("{:.2f},{},{:.3f},{:.3f}\n", r.t, r.pts.size(), x, y);
  if (map_) {
    write_course_map(*map_, dir + "/map.map");
    write_map_server(*map_, dir + "/map.pgm", dir + "/map.yaml");
  }
  const auto worst = stops_.worst_s();
  const nlohmann::json rep = {
      {"world", world_.name},
      {"success", success(o)},
      {"final_state", st},
      {"time_s", now_ * 1e-6},
      {"distance_m", distance_m_},
      {"coverage", cov},
      {"home_err_m", home},
      {"collisions", collisions_},
      {"frontier_updates", frontiers_.size()},
      {"messages", messages_},
      {"command_gaps", command_gaps_json(stops_.gaps())},
      {"stop_latency_s", worst ? nlohmann::json(*worst) : nlohmann::json(nullptr)},
      {"stopped_because", stopped_because.empty() ? st : stopped_because},
      {"wall_time_s", wall_time_s}};
  std::ofstream(dir + "/report.json") << json_text(rep) << "\n";
}

}  // namespace mbot::planning
