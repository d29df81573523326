// What the viewer keeps between messages, without LCM or a clock (times are passed in): the
// message rates and ages of every channel (lcm-spy's table), the map as last sent to the pages
// (so that only its changes travel), and the clock of a log's playback.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/base64.hpp"
#include "common/geometry.hpp"
#include "common/occupancy_grid.hpp"

namespace mbot::viewer {

using mbot::base64;  ///< common/base64.hpp

/// Message rates and ages per channel. A channel is "silent" when nothing has come for
/// max(silent_periods x its usual period, min_silent_s).
class ChannelMonitor {
 public:
  double window_s = 2.0;  ///< the rate is counted over this much of the past
  double silent_periods = 5.0, min_silent_s = 1.0;

  void on_message(const std::string& channel, const std::string& type, size_t bytes,
                  int64_t now_us);
  /// [{"name", "type", "count", "bytes", "rate_hz", "age_s", "silent"}, ...] sorted by name.
  nlohmann::json snapshot(int64_t now_us);

 private:
  struct Stats {
    std::string type;
    int64_t count = 0, bytes = 0, last_us = 0;
    std::deque<int64_t> recent;  ///< arrival times within the window
    double period_s = 0;         ///< smoothed time between messages
  };
  std::map<std::string, Stats> stats_;
};

/// The occupancy map as the pages have it. update() takes the newest map and says what changed:
/// {"type": "map", "full": bool, "width", "height", "origin": [x, y], "resolution",
///  "runs": [[first_cell, base64 of the cells' int8 log-odds], ...]} or null when nothing did.
/// A change of size, origin or resolution (or the first map) sends the whole map.
class MapChanges {
 public:
  /// Cells closer than merge_gap unchanged cells apart go in one run.
  int merge_gap = 16;
  nlohmann::json update(const OccupancyGrid& g, int64_t utime);
  /// The whole map as the pages have it (for a page that just opened), or null before any map.
  nlohmann::json full(int64_t utime) const;
  bool empty() const { return sent_.cells.empty(); }
  /// The size of the whole map as one message (what each update would cost without changes).
  size_t whole_bytes() const { return sent_.cells.size() * 4 / 3 + 200; }

 private:
  OccupancyGrid sent_;
};

/// The true pose at a time (the simulator's TRUE_POSE, kept for the last seconds), to give the
/// SLAM pose's error at its own time rather than against whichever true pose came last.
class TruthAligner {
 public:
  /// s of truth kept: a SLAM that lags the simulator (a loaded machine, in real time) still gets
  /// its error (with 3 s, the viewer_live test once waited 30 s for the first one under load)
  double keep_s = 10.0;
  void add(const TimedPose& truth);
  /// The true pose nearest utime (within 0.05 s), or nullopt.
  std::optional<Pose2> at(int64_t utime) const;

 private:
  std::deque<TimedPose> recent_;
};

/// Where the simulator's truth lies in the SLAM frame, so that both are drawn on the SLAM map and
/// the pose error means something. Full SLAM maps in the frame it started in (its first pose is
/// where the robot then was: the transform is found there); mapping mode uses the truth's own
/// frame; localization keeps the frame of the map it localizes in: the current one (the frame
/// stays) or a map file (taken to be in the world's frame, as the tasks' given maps are). Until
/// SLAM says its mode (a log without SLAM_STATUS never does), the world's frame is taken for
/// drawing and no error is measured.
class TruthFrame {
 public:
  /// A SLAM_MODE request seen on the bus: whether it names a map file.
  void on_request(bool map_file) { request_map_file_ = map_file; }
  /// SLAM_STATUS: its mode; scans counting down means SLAM restarted.
  void on_status(int mode, int64_t scans);
  /// A SLAM pose and the truth at its time: fixes a full start's transform when it is due.
  void on_slam_pose(const Pose2& slam, const std::optional<Pose2>& truth);
  bool known() const { return known_; }
  /// Known and said by SLAM: the pose error means something.
  bool measured() const { return known_ && status_seen_; }
  /// A true (world) pose in the SLAM frame; only when known().
  Pose2 to_slam(const Pose2& world) const { return compose(world_to_slam_, world); }
  static constexpr int kMapping = 0, kLocalization = 1, kFull = 2;  ///< slam_mode_t's

 private:
  bool status_seen_ = false, known_ = true, request_map_file_ = false;
  int mode_ = -1;
  int64_t scans_ = 0;
  Pose2 world_to_slam_;
};

/// The clock of a log's playback: position in the log's own time, speed, play/pause, seek.
class PlaybackClock {
 public:
  PlaybackClock(int64_t first_us, int64_t last_us)
      : first_(first_us), last_(last_us), at_(first_us) {}
  /// Advances by wall seconds at the current speed (nothing while paused); returns the new
  /// position.
  int64_t advance(double wall_s);
  void play();  ///< at the end: from the start again
  void pause() { playing_ = false; }
  /// Moves to t (clamped to the log); returns true when that is backwards (the state must be
  /// rebuilt).
  bool seek(int64_t t_us);
  void set_speed(double s);
  int64_t position() const { return at_; }
  bool playing() const { return playing_; }
  double speed() const { return speed_; }
  nlohmann::json state() const;

 private:
  int64_t first_, last_, at_;
  double speed_ = 1.0;
  bool playing_ = true;
};

}  // namespace mbot::viewer
