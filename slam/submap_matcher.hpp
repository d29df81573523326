// Loop-closure matching of one scan against a submap: an exhaustive correlative search over a wide
// window, made fast by branch and bound over precomputed max grids (Hess et al., "Real-Time Loop
// Closure in 2D LIDAR SLAM", ICRA 2016, sec. V, as Cartographer's FastCorrelativeScanMatcher2D).
// The score of a pose is the mean over the scan's points of exp(-d^2 / 2 sigma^2), d the distance
// to the submap's nearest wall (its likelihood field), in [0, 1]. The best pose is then refined
// to sub-cell accuracy by the local matcher (scan_matcher.hpp) on the same field.
//
// A look-alike place (a repetitive corridor, two equal rooms) has more than one good pose: after
// the best, the search runs again outside a neighbourhood of it, and the match is ambiguous when
// that second peak scores within `ambiguity_ratio` of the best. An ambiguous match is refused, and
// so is a best pose on the edge of the window (no peak: the true pose may lie beyond it).
#pragma once

#include <vector>

#include "common/geometry.hpp"
#include "common/occupancy_grid.hpp"
#include "slam/likelihood_field.hpp"
#include "slam/scan.hpp"

namespace mbot::slam {

struct SubmapMatchOptions {
  double window_xy = 1.0;      ///< m, half-width of the search around the guess
  double window_theta = 0.35;  ///< rad
  int depth = 5;               ///< precomputed levels: the coarsest step is 2^depth cells
  double min_score = 0.55;     ///< best mean score to accept
  /// A second peak outside (exclusion_xy, exclusion_theta) of the best that scores at least this
  /// fraction of it makes the match ambiguous.
  double ambiguity_ratio = 0.9;
  double exclusion_xy = 0.25, exclusion_theta = 0.15;
  int min_points = 20;  ///< fewer hits than this: no match is tried
  /// Score of a point in a cell the submap never observed (far from its walls): neither evidence
  /// for the pose (a wall there) nor against it (observed free space scores near 0).
  double unknown_score = 0.3;
  /// The matched pose must be on a cell the submap observed as free: a scan from a corridor the
  /// submap never saw cannot be placed in one it did.
  bool require_free_at_pose = true;
  /// Free-space consistency: at the matched pose, the share of the scan's beams that pass through
  /// a wall of the submap (a cell of at least `wall_log_odds`) more than `through_margin` (m)
  /// before their end, and end away from its walls. A place one corridor away can fit the walls
  /// it sees, but its beams cross the walls the submap saw between; more than this share refuses
  /// the match.
  double max_through_walls = 0.05;
  int wall_log_odds = 20;
  double through_margin = 0.1;
  /// Beams are checked up to this range only (m; 0: whole): the range the submap was drawn to
  /// (the graph back end sets it), beyond which its walls are not what the beam passed.
  double through_max_range = 0;
  /// The submap's likelihood field: its own (sigma 0.05 m), not the map's. The simulator
  /// profile's 0.03 m made closures in the small worlds more precise (simple room 0.041 -> 0.033
  /// m RMS) but lost 3 of 4 maze runs (docs/slam.md).
  FieldOptions field;
  void validate() const;
};

struct SubmapMatch {
  bool ok = false;             ///< accepted: good score, not ambiguous
  bool ambiguous = false;      ///< a second peak scored close to the best
  Pose2 pose;                  ///< the scan's pose in the submap's frame (refined)
  double score = 0;            ///< best mean score found (0 when none reached min_score)
  double second_score = 0;     ///< the best score outside the best's neighbourhood
  double through_walls = 0;    ///< share of the beams through the submap's walls at `pose`
  bool crossed_walls = false;  ///< refused for it (more than max_through_walls)
};

/// A submap prepared for matching: its likelihood field and the precomputed max grids.
class SubmapMatcher {
 public:
  SubmapMatcher(const OccupancyGrid& submap, const SubmapMatchOptions& o);
  /// points: the scan's beams (hits are used) in the robot frame; guess: the robot's pose in the
  /// submap's frame.
  /// window_xy / window_theta > 0: a smaller search than the options' (the drift that is possible).
  SubmapMatch match(const std::vector<BeamPoint>& points, const Pose2& guess, double window_xy = 0,
                    double window_theta = 0) const;
  const LikelihoodField& field() const { return field_; }
  /// The share of the beams (robot frame) that pass through a wall of the submap at `pose`.
  double through_walls(const std::vector<BeamPoint>& points, const Pose2& pose) const;

 private:
  struct Candidate {
    int a = 0, dx = 0, dy = 0;  ///< angle index, offset in cells (lower corner at this level)
    float score = 0;
  };
  struct Rotated {  ///< the scan's cells at one angle, translated by the guess
    double theta = 0;
    std::vector<int> cx, cy;
  };
  float score(const Rotated& r, int level, int dx, int dy) const;
  /// Best leaf above `floor` (and outside the exclusion zone around `excl` when given).
  Candidate search(const std::vector<Rotated>& rot, int wx, float floor, const Candidate* excl,
                   int excl_cells, int excl_angles) const;

  SubmapMatchOptions o_;
  LikelihoodField field_;
  int w_ = 0, h_ = 0, pad_ = 0;
  double ox_ = 0, oy_ = 0, res_ = 0.05;
  std::vector<uint8_t> free_;                 ///< observed free cells of the submap
  std::vector<uint8_t> wall_;                 ///< its walls (wall_log_odds or more)
  std::vector<std::vector<uint8_t>> levels_;  ///< (w+pad) x (h+pad), max over 2^k cells
};

}  // namespace mbot::slam
