// Offline replay: a log's odometry and scans through the SLAM library in log order, with time
// taken from the log. The sources decode their formats into a SensorLog (LCM logs:
// slam/log_source_lcm.hpp; CARMEN logs: from_carmen below); replay() is the same for all.
#pragma once

#include <functional>
#include <string>
#include <variant>
#include <vector>

#include "slam/carmen.hpp"
#include "slam/slam.hpp"

namespace mbot::slam {

/// Per-beam times of logged scans: as logged; spread over the scan period ending at utime (start:
/// beginning at utime); auto = spread only when the logged times span less than a tenth of the
/// period (the course's driver stamps a whole revolution within ~0.2 ms).
enum class BeamTimes { kLog, kAuto, kStart, kEnd };
BeamTimes parse_beam_times(const std::string& s);  ///< throws std::invalid_argument

/// Applies BeamTimes to successive scans (the period is the time between scan stamps).
class BeamTimer {
 public:
  explicit BeamTimer(BeamTimes mode) : mode_(mode) {}
  void apply(LaserScan& scan);

 private:
  BeamTimes mode_;
  int64_t last_utime_ = -1;
};

/// What a log holds for SLAM, decoded.
struct SensorLog {
  std::vector<std::variant<TimedPose, LaserScan>> events;  ///< odometry and scans, log order
  std::vector<TimedPose> truth;                            ///< ground truth, sorted by time
  std::vector<TimedPose> log_slam;                         ///< the log's own SLAM poses
  int64_t clock_offset = 0;                    ///< robot clock -> ground-truth clock (us)
  int64_t bad_messages = 0;                    ///< events that did not decode (skipped)
  std::vector<std::string> trajectory_stamps;  ///< per scan, when the format has its own stamps
  bool odometry_per_scan = false;  ///< each scan's odometry comes with it (CARMEN FLASER)
  /// What does not fit the replay's assumptions (a cut-off end, missing or mistyped channels),
  /// one sentence each, said to the user before the replay.
  std::vector<std::string> warnings;
};

/// A CARMEN log as a SensorLog: each FLASER line's odometry, then its scan.
SensorLog from_carmen(const CarmenLog& c);

struct ReplayResult {
  std::vector<TimedPose> trajectory;  ///< per scan, its reference time and pose
  std::vector<std::string> lines;     ///< trajectory.txt: "time x y theta" per scan
};

/// With the pose-graph back end: every processed scan's pose becomes its node's optimized pose,
/// the scans between them follow it (their offset from the last node as estimated online).
void smooth_with_graph(std::vector<TimedPose>& trajectory, const std::vector<bool>& processed,
                       const GraphBackend& graph);

/// Runs the log through slam. Scans wait until odometry covers them (unless the log gives each
/// scan's odometry with it); in mapping mode each scan's pose is the ground truth at its time
/// (scans without one are skipped). With the graph back end, the graph is optimized at the end and
/// the trajectory is the optimized one (smooth_with_graph). progress(fraction) is called now and
/// then.
ReplayResult replay(Slam& slam, const SensorLog& log, BeamTimes beam_times,
                    const std::function<void(double)>& progress = {});

}  // namespace mbot::slam
