// The slam process's logic without the bus: scans wait until odometry covers them, then go
// through SLAM; mapping mode takes the latest ground truth as the pose; the mode can be switched
// at run time (a new Slam, in a given map or in the map built so far). The process only
// subscribes, calls and publishes what outputs() returns.
#pragma once

#include <deque>
#include <memory>
#include <optional>
#include <vector>

#include "slam/slam.hpp"

namespace mbot::slam {

struct NodeOutput {
  SlamUpdate update;  ///< SLAM_POSE
  bool particles;     ///< publish SLAM_PARTICLES (a processed scan, not mapping mode)
  bool map;           ///< publish SLAM_MAP (about 1 Hz of scan time)
};

class SlamNode {
 public:
  /// fixed_map: the map to localize in (and the grid to map on); required for localization.
  SlamNode(const SlamOptions& o, std::optional<OccupancyGrid> fixed_map);
  void on_odometry(const TimedPose& p);
  void on_scan(LaserScan s);
  void on_truth(const TimedPose& p);
  /// New mode; map: a map to localize in (nullopt keeps the current one, or localizes in the map
  /// built so far). Throws std::invalid_argument when localization has no map.
  void switch_mode(Mode m, std::optional<OccupancyGrid> map);
  /// What the scans since the last call produced, in order.
  std::vector<NodeOutput> take_outputs();
  const Slam& slam() const { return *slam_; }
  Mode mode() const { return o_.mode; }

 private:
  void process();
  std::unique_ptr<Slam> make(Mode m) const;
  SlamOptions o_;
  std::optional<OccupancyGrid> fixed_;
  std::unique_ptr<Slam> slam_;
  std::deque<LaserScan> pending_;
  std::deque<TimedPose> truth_;
  std::vector<NodeOutput> out_;
  int64_t last_map_ = -10'000'000;
};

}  // namespace mbot::slam
