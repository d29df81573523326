// The slam process's logic without the bus: scans wait until odometry covers them, then go
// through SLAM; mapping mode takes the latest ground truth as the pose; the mode can be switched
// at run time (a new Slam, in a given map or in the map built so far). The process only
// subscribes, calls and publishes what outputs() returns.
#pragma once

#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/odometry_continuity.hpp"
#include "slam/checkpoint.hpp"
#include "slam/slam.hpp"

namespace mbot::slam {

struct NodeOutput {
  SlamUpdate update;  ///< SLAM_POSE
  bool particles;     ///< publish SLAM_PARTICLES (a processed scan, not mapping mode)
  bool map;           ///< publish SLAM_MAP (about 1 Hz of scan time)
};

/// SLAM_STATUS: the filter's health after a processed scan (what a mission needs to trust the
/// pose: the core particles' spread and how much of the scan the map explains).
struct SlamStatus {
  int64_t utime = 0;
  Mode mode = Mode::kFull;
  bool global = false;  ///< started from hypotheses over the whole map
  int64_t scans = 0;
  double spread_m = 0, fit = 0;
};

class SlamNode {
 public:
  /// fixed_map: the map to localize in (and the grid to map on); required for localization.
  SlamNode(const SlamOptions& o, std::optional<OccupancyGrid> fixed_map);
  void on_odometry(const TimedPose& p);
  void on_scan(LaserScan s);
  void on_truth(const TimedPose& p);
  /// Where a new filter starts: the profile's initial pose, a given pose, or hypotheses over the
  /// whole map (localization only).
  enum class Start { kKeep, kAtPose, kGlobal };
  /// New mode; map: a map to localize in (nullopt keeps the current one, or localizes in the map
  /// built so far). Throws std::invalid_argument when localization has no map, or a global start
  /// is asked for in another mode.
  void switch_mode(Mode m, std::optional<OccupancyGrid> map, Start start = Start::kKeep,
                   const Pose2& pose = {});
  /// Resume from a saved state (a restarted process): applied at the first odometry when it is
  /// this run's (at most max_age_s before that odometry, not after it; saved in another mode, the
  /// node takes that mode first: a slam restarted mid-task starts in its profile's), else
  /// dropped; take_note() says which.
  void resume_from(SlamCheckpoint c, double max_age_s = 120.0);
  /// The saved state to write now (after an output with a map), in this node's mode.
  SlamCheckpoint checkpoint() const;
  /// What happened to a checkpoint given to resume_from (empty: nothing new).
  std::string take_note() { return std::exchange(note_, {}); }
  /// The checkpoint file ("" = none), if it exists, for resume_from; a bad one: its reason
  /// (returned), and a fresh start.
  std::string resume_from_file(const std::string& path);
  /// Writes the checkpoint to path ("" = none); returns the error, or "".
  std::string save_checkpoint(const std::string& path) const;
  /// What the scans since the last call produced, in order.
  std::vector<NodeOutput> take_outputs();
  const Slam& slam() const { return *slam_; }
  Mode mode() const { return o_.mode; }
  /// The status that goes with an output's update.
  SlamStatus status(const SlamUpdate& u) const;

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
  OdometryContinuity odometry_;  // a restarted board's odometry continued from the last pose
  /// Switches to a checkpoint's mode (false when that is refused).
  bool take_mode_of(const SlamCheckpoint& c);
  std::optional<SlamCheckpoint> resume_;
  double resume_max_age_s_ = 0;
  std::string note_;
};

}  // namespace mbot::slam
