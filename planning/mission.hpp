// The explore-and-return mission, judged from outside the robot (simulation: the true pose and
// the true map): did it come home, without collisions, having mapped the reachable free space?
// `mbot_mission` (the demo's monitor) and `./mbot eval explore` judge it the same way.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/geometry.hpp"
#include "common/occupancy_grid.hpp"
#include "common/plot.hpp"
#include "common/settings.hpp"
#include "common/stop_latency.hpp"
#include "common/time_guard.hpp"
#include "sim/world.hpp"

namespace mbot::planning {

struct MissionOptions {
  double success_radius = 0.05;         ///< m: the true final pose this close to the start is home
  double coverage_robot_radius = 0.12;  ///< m: free space reachable with this radius counts
  double min_coverage = 0.98;           ///< task 3's success: this share of it mapped free
};
settings::Fields mission_fields(MissionOptions& o);

/// Share of the true map's free space reachable from start (4-connected, cells at least
/// robot_radius from a wall) that the SLAM map, built in the start frame, knows as free.
double explored_coverage(const OccupancyGrid& true_map, const Pose2& start,
                         const OccupancyGrid& slam_map, double robot_radius);
/// The cells explored_coverage counts against the map, reachable but not free in the SLAM map
/// (their centres, in the true map's frame), for the pictures: never seen (unknown), or seen as
/// a wall where the truth is free (a wall drawn from a drifted pose).
struct Unexplored {
  std::vector<std::pair<double, double>> unseen, walled;
  size_t reachable = 0;     ///< cells in all
  double coverage() const;  ///< explored_coverage: the reachable share not in unseen or walled
};
Unexplored unexplored_cells(const OccupancyGrid& true_map, const Pose2& start,
                            const OccupancyGrid& slam_map, double robot_radius);
/// Those cells as a picture's layers (cyan: unseen, red: walled), labelled with their counts.
void add_unexplored(Plot& p, const Unexplored& u);

}  // namespace mbot::planning

namespace mbot::planning {

/// What the mission monitor hears, accumulated (the demo's `mbot_mission`).
class MissionRecord {
 public:
  explicit MissionRecord(const sim::World& world) : world_(world) {}
  void on_truth(int64_t utime, const Pose2& p);
  /// A motor command (MBOT_MOTOR_COMMAND, MBOT_WHEEL_PWM) arrived: the stop latency's clock.
  void on_command(const std::string& channel) { stops_.on_command(channel); }
  const StopLatency& stops() const { return stops_; }
  void on_slam_pose(const Pose2& start_frame_pose);
  void on_collisions(int total) { collisions_ = total; }
  void on_map(OccupancyGrid map) { map_ = std::move(map); }
  /// Returns true when the state changed. Completed or failed ends the mission.
  bool on_state(int state);
  void on_frontiers(double t_s, const std::vector<std::pair<double, double>>& start_frame_goals);
  void on_message(double t_s, const std::string& m);
  /// The bus clock (MBOT_TIMESYNC); a time one bad message claims is refused (common/time_guard).
  void on_time(int64_t utime) {
    if (clock_.accept(utime)) now_ = std::max(now_, utime);
  }
  int64_t times_refused() const { return clock_.refused(); }

  bool done() const;
  int64_t now_us() const { return now_; }
  double distance_m() const { return distance_m_; }
  int collisions() const { return collisions_; }
  size_t frontier_updates() const { return frontiers_.size(); }
  int state() const { return state_; }
  std::string state_name() const;
  double home_err_m() const;  ///< -1 without ground truth
  double coverage(const MissionOptions& o) const;
  bool success(const MissionOptions& o) const;

  /// Writes dir/map.png, frontiers.png, frontiers.csv, map.map, map.pgm + map.yaml and
  /// report.json (time_s, distance_m, coverage, home_err_m, collisions, final_state, success, ...).
  void write(const std::string& dir, const MissionOptions& o, const std::string& stopped_because,
             double wall_time_s) const;

 private:
  struct Frontiers {
    double t;
    std::vector<std::pair<double, double>> pts;  ///< world frame
  };
  const sim::World& world_;
  std::vector<double> tx_, ty_, sx_, sy_;
  std::optional<Pose2> truth_start_, truth_last_;
  double distance_m_ = 0;
  int collisions_ = 0, state_ = -1;
  int64_t now_ = 0;
  TimeGuard clock_;
  StopLatency stops_;
  std::optional<OccupancyGrid> map_;
  std::vector<Frontiers> frontiers_;
  std::vector<std::string> messages_;
};

}  // namespace mbot::planning
