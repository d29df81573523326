// SLAM pipeline: mapping only (poses given), localization only (map given), or full SLAM.
//
// Full SLAM keeps one occupancy map, updated with the estimated pose after every processed scan,
// and localizes against it with the particle filter. The particles' proposal is the scan-matched
// pose (correlative search + Gauss-Newton on the likelihood field, see scan_matcher.hpp) with the
// match's covariance, in the spirit of Grisetti et al. 2007's improved proposal: with one shared
// map, one match per scan equals a match per particle. Without a good match the plain odometry
// action model is used. Scans are processed after the robot has moved a little (like GMapping's
// linear/angular update), every scan's pose is still reported (odometry in between).
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <random>

#include "common/geometry.hpp"
#include "common/occupancy_grid.hpp"
#include "slam/global_search.hpp"
#include "slam/graph_backend.hpp"
#include "slam/likelihood_field.hpp"
#include "slam/mapping.hpp"
#include "slam/particle_filter.hpp"
#include "slam/scan.hpp"
#include "slam/scan_matcher.hpp"

namespace mbot::slam {

enum class Mode { kMapping, kLocalization, kFull };
const char* mode_name(Mode m);
Mode parse_mode(const std::string& s);  ///< throws std::invalid_argument
std::vector<std::string> mode_names();  ///< full, mapping, localization

struct SlamOptions {
  Mode mode = Mode::kFull;
  MapperOptions mapper;
  PfOptions pf;
  FieldOptions field;
  MatcherOptions matcher;
  GraphOptions graph;  ///< full SLAM: the pose-graph back end (graph_backend.hpp), off by default
  /// Localization with a global start: the first scan searched over the whole map
  /// (global_search.hpp); the particles start at its best hypothesis.
  GlobalSearchOptions global_search;
  bool scan_matching = true;
  double proposal_inflation = 1.0;  ///< scales the match covariance used as the proposal
  /// Full SLAM: a scan turned more than this (rad, between its first and last beam's odometry)
  /// localizes but is not written into the map (turning scans carry the largest distortion).
  /// 0 = always map.
  double map_max_turn = 0.0;
  /// Full SLAM: after this many processed scans (0 = never), the cells they observed well
  /// (|log-odds| >= freeze_min_abs) are frozen. The first scans are taken at the known start
  /// pose, so the map around home stays as first seen and anchors the pose when the robot
  /// comes back (a loop closure at home, without rewriting the rest of the map).
  int freeze_after_scans = 0;
  int freeze_min_abs = 12;
  /// Full SLAM with freezing: while the estimate is within this distance (m) of the initial pose,
  /// each processed scan is also matched against the frozen home map alone (a wider search, a
  /// loose prior); where it fits (at least home_relocalize_min_inliers of the beams on frozen
  /// walls), the estimate and the particles move onto it. A loop closure at home: drifted cells
  /// mapped since cannot pull the pose off the home map. 0 = off.
  double home_relocalize_radius = 0.0;
  double home_relocalize_min_inliers = 0.8;
  // map created for mapping / full SLAM
  double map_size_x = 10.0, map_size_y = 10.0, map_origin_x = -5.0, map_origin_y = -5.0,
         resolution = 0.05;
  double field_window = 12.0;   ///< m, side of the local likelihood field (0: whole map)
  /// m: beams are scored (matcher, particle filter) out to this range, mapped only out to the
  /// mapper's (0: the mapper's). A far wall already in the map fixes the pose along a corridor.
  double score_range = 0.0;
  int field_rebuild_every = 1;  ///< processed scans between rebuilds of the field
  double field_rebuild_dist =
      1.0;  ///< m: rebuild anyway once the robot is this far from its center
  double update_min_xy = 0.0,
         update_min_theta = 0.0;  ///< process a scan only after this much motion
  double angle_sign = -1.0;       ///< beam angle convention (course: -1)
  double min_range = 0.10;
  Pose2 initial_pose;
  bool global_localization = false;
  uint64_t seed = 1;
  void validate() const;
  /// The map SLAM builds takes this grid's resolution, size and origin (a given map).
  void fit_map_to(const OccupancyGrid& g);
};

struct SlamUpdate {
  int64_t utime = 0;  ///< the scan's reference time (its last beam)
  Pose2 pose;
  bool processed = false;  ///< false: carried forward by odometry (not enough motion)
  bool matched = false;
  double spread = 0;
  int injected = 0;
  double fit = 0;  ///< the scan match's inlier fraction (0 when no match was tried)
};

class Slam {
 public:
  explicit Slam(const SlamOptions& o);
  /// Localization: the fixed map. Throws std::invalid_argument for an empty map.
  void set_map(const OccupancyGrid& map);
  /// Localization: starts again from hypotheses over the whole map on the next scan (a global
  /// localization that settled on a pose the scans do not fit).
  void restart_global();
  void add_odometry(int64_t utime, const Pose2& p);
  /// True when odometry covers the scan (both ends can be interpolated).
  bool odometry_covers(const LaserScan& scan) const;
  int64_t latest_odometry() const { return odom_.empty() ? -1 : odom_.back().utime; }
  /// Processes one scan. In mapping mode, given_pose is the robot pose at the scan's reference
  /// time.
  SlamUpdate add_scan(const LaserScan& scan, const std::optional<Pose2>& given_pose = std::nullopt);
  const SlamOptions& options() const { return o_; }
  const OccupancyGrid& map() const { return map_; }
  const ParticleFilter& filter() const { return pf_; }
  const ScanStats& scan_stats() const { return stats_; }
  int64_t scans_processed() const { return processed_; }
  /// Scans whose pose was moved onto the frozen home map (home_relocalize_radius).
  int64_t home_relocalizations() const { return home_fixes_; }
  int64_t scans_seen() const { return seen_; }
  /// The pose-graph back end (full SLAM with graph.enabled), else nullptr.
  const GraphBackend* graph() const { return graph_.get(); }
  /// The end of a log: the graph optimizes what is pending and the map follows. True when the
  /// graph exists.
  bool finish_graph();
  Pose2 pose() const { return pose_; }
  /// Started (a first scan processed, or resumed).
  bool started() const { return started_; }
  /// The state a restarted process resumes from (slam/checkpoint.hpp): the map (and frozen home
  /// map), the estimate and the odometry it goes with, at the last scan, and the filter's
  /// likelihood averages (augmented MCL).
  struct State {
    int64_t utime = 0;
    Pose2 pose, odom;
    int64_t processed = 0;
    const OccupancyGrid* map = nullptr;
    const std::vector<uint8_t>* frozen = nullptr;
    ParticleFilter::Averages averages;
  };
  State state() const;
  /// Resumes from a saved state (before any scan): the map, the frozen home map, the estimate
  /// (particles around it) at the saved odometry; the odometry since then moves it on; the
  /// filter's likelihood averages ({0, 0}: start them afresh). Throws std::invalid_argument when
  /// the map's grid is not this SLAM's, or a scan came already.
  void resume(const Pose2& pose, const Pose2& odom, int64_t processed, const OccupancyGrid& map,
              const std::vector<uint8_t>& frozen, const ParticleFilter::Averages& averages);

 private:
  bool odom_at(int64_t t, Pose2& out) const;
  void rebuild_field(const Pose2& around);
  /// The first scan: particles at the initial pose (or over the map), the first map update.
  void start(const std::vector<BeamPoint>& beams, const Pose2& odom);
  /// The scan-matched proposal around the predicted pose; false when there is no good match.
  bool propose_by_matching(const std::vector<BeamPoint>& beams, const Pose2& predicted,
                           const Pose2& step);

  /// Moves the estimate and the particles by a rigid transform and replaces the map (a pose-graph
  /// correction); the frozen home map is dropped (the graph anchors home instead).
  void relocate(const Pose2& transform, OccupancyGrid map);

  SlamOptions o_;
  Mapper mapper_;
  std::unique_ptr<GraphBackend> graph_;
  ParticleFilter pf_;
  OccupancyGrid map_;
  std::vector<uint8_t> frozen_;  ///< see SlamOptions::freeze_after_scans
  void map_scan(const std::vector<BeamPoint>& beams);
  void build_home_field();
  LikelihoodField field_;
  LikelihoodField home_field_;  ///< the frozen cells alone, around home
  void relocalize_at_home(const std::vector<BeamPoint>& beams);
  int64_t home_fixes_ = 0;
  double last_fit_ = 0;
  std::mt19937_64 rng_;
  std::deque<TimedPose> odom_;
  bool started_ = false;
  Pose2 pose_, last_odom_, last_processed_odom_;
  ScanStats stats_;
  int64_t processed_ = 0, seen_ = 0, last_utime_ = 0;
  bool field_whole_ = false;
  int since_rebuild_ = 1 << 30;
  Pose2 field_center_;
};

}  // namespace mbot::slam
