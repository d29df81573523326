// Global localization's first guess: an exhaustive correlative search of one scan over the whole
// map (Olson, "Real-Time Correlative Scan Matching", 2009, the coarse-to-fine idea; Cartographer's
// global localization searches the same way with branch and bound), instead of weighing a few
// thousand random particles. Random hypotheses are too sparse in (x, y, theta): in a 5 x 4 m room,
// 3000 of them put one within 7 cm and 10 degrees of the robot in about one start in eight,
// so a look-alike place hit closely scored best (task 2 localized in the wrong corner in 3 of 10
// seeds). Here every free cell at step_xy and every heading at step_theta is scored on a field
// blurred to the step, the best distinct candidates are refined by the scan matcher on the fine
// field, and the best refined one wins.
#pragma once

#include <vector>

#include "common/geometry.hpp"
#include "common/occupancy_grid.hpp"
#include "slam/likelihood_field.hpp"
#include "slam/scan.hpp"
#include "slam/scan_matcher.hpp"

namespace mbot::slam {

struct GlobalSearchOptions {
  double step_xy = 0.10;     ///< m between candidate positions (the coarse field's sigma)
  double step_theta = 0.07;  ///< rad between candidate headings (4 degrees)
  int max_beams = 90;        ///< beams scored in the coarse search (evenly subsampled)
  int keep = 16;             ///< distinct candidates refined by the scan matcher
  double min_separation_xy = 0.25;    ///< m: closer candidates are one (unless turned apart)
  double min_separation_theta = 0.35; ///< rad
  /// The coarse search's size bound: a larger map is searched with a coarser step_xy.
  double max_poses = 4e6;
  void validate() const;
};

struct GlobalHypothesis {
  Pose2 pose;
  double score = 0;       ///< mean fine-field log-likelihood per beam at the pose (<= 0)
  double inlier_fraction = 0;
};

/// The refined candidates, best first (empty: no beam hit anything or no free cell). beams: the
/// scan in the robot frame; map: the free cells (log-odds < 0) are where the robot may be; fine:
/// the localization field of the map; matcher: the scan matcher's options (its window and prior
/// are widened to the search step here).
std::vector<GlobalHypothesis> global_search(const OccupancyGrid& map, const LikelihoodField& fine,
                                            const std::vector<BeamPoint>& beams,
                                            const MatcherOptions& matcher,
                                            const GlobalSearchOptions& o = {});

}  // namespace mbot::slam
