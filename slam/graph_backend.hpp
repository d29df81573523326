// The pose-graph back end beside the particle filter (docs/slam.md, "Pose graph"). The filter is
// the front end: each scan it processes becomes a node, with an edge from the previous node (its
// relative motion as the filter saw it). Nodes are grouped into submaps of `submap_scans`
// consecutive scans, rendered rigidly once complete. Every `closure_every` nodes, the newest scan
// is matched (branch and bound, submap_matcher.hpp) against the complete submaps near it that are
// not its own recent past; an accepted match is a loop-closure edge under a robust loss. After new
// closures the graph is optimized, the map re-rendered from the optimized poses, and the front end
// moved onto the result (Slam::relocate) so the pose it reports and the map it matches against
// are the corrected ones.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "common/geometry.hpp"
#include "common/occupancy_grid.hpp"
#include "slam/mapping.hpp"
#include "slam/pose_graph.hpp"
#include "slam/scan.hpp"
#include "slam/submap_matcher.hpp"

namespace mbot::slam {

struct GraphOptions {
  bool enabled = false;
  int submap_scans = 30;        ///< processed scans per submap
  int closure_every = 3;        ///< try closing a loop at every k-th node
  double search_radius = 4.0;   ///< m: submaps whose scans were taken this close are tried
  int skip_recent_nodes = 100;  ///< submaps holding one of the last N nodes are not searched
  int max_submaps_per_try = 3;  ///< the nearest ones
  /// Beams are drawn into submaps up to this range (m; 0: the mapper's). Long-range lidars
  /// (Intel's SICK: 20 m) would make every submap huge; closures need the near walls.
  double submap_max_range = 6.0;
  /// New closures are optimized at most once per this many nodes (the optimization and the
  /// re-rendered map cost more than a scan).
  int optimize_every_nodes = 50;
  /// An optimization that moved no node by more than this (m, or this / 1 m in heading) leaves
  /// the front end and its map as they are (the graph keeps its poses).
  double min_shift = 0.02;
  int matcher_cache = 8;  ///< submaps kept prepared for matching (most recently used)
  /// The map after a correction: each complete submap's grid resampled at its optimized pose
  /// (Cartographer's way), the scans since the last submap drawn beam by beam; false: every
  /// scan's beams drawn again at their optimized poses (far slower on a long log, and the beams
  /// reach the mapper's full range instead of submap_max_range).
  bool render_from_submaps = true;
  /// Sequential edges: std of the front end's relative motion, a floor plus a part per m / rad.
  /// The filter is locally far better than odometry (mm per scan): loose sequential edges let
  /// the closures' own noise bend the graph (Intel: 0.0275 m relation error with 1 cm + 2 %/m,
  /// 0.0228 m with 3 mm + 2 %/m; docs/slam.md).
  double odom_sigma_xy = 0.002, odom_sigma_xy_per_m = 0.01;
  double odom_sigma_theta = 0.002, odom_sigma_theta_per_rad = 0.01;
  double closure_sigma_xy = 0.03, closure_sigma_theta = 0.02;  ///< loop-closure edges
  /// Consistency with the graph: the search window is the drift the front end can have gathered
  /// between the submap and the scan, a floor plus a share of the path between them in the graph
  /// (m per m, rad per m; the shortest path over sequential and accepted closure edges, so a
  /// place already closed with is searched narrowly), capped by match.window_xy / window_theta. A
  /// look-alike place one corridor away is outside it unless the robot drove far enough to be that
  /// lost.
  double drift_xy = 0.1, drift_xy_per_m = 0.05;
  double drift_theta = 0.05, drift_theta_per_m = 0.02;
  /// Confirmation of a new loop: where the graph does not yet hold the submap close to the scan
  /// (the drift window reaches match.window_xy), its matches become closures once `min_chain`
  /// consecutive tries of it (no more than `chain_gap_nodes` apart) matched, unambiguously, and
  /// put the robot at the same place (the correction the previous one implied predicts the new
  /// one to `chain_xy` / `chain_theta`); an ambiguous, through-walls or inconsistent match breaks
  /// the chain. A look-alike place seldom fits the scan unambiguously several times in a row
  /// while its twin's peak comes and goes (maze seed 6: one scan between ambiguous ones closed
  /// 0.89 m off, and the closures after it were searched narrowly around it). Matches inside a
  /// narrower window are closures at once. 1: every match is a closure at once.
  int min_chain = 3;
  int chain_gap_nodes = 10;
  double chain_xy = 0.1, chain_theta = 0.05;
  SubmapMatchOptions match;
  PoseGraphOptions graph;
  void validate() const;
};

struct GraphStats {
  int64_t nodes = 0, submaps = 0;
  int64_t closures_tried = 0, closures_accepted = 0, closures_ambiguous = 0;
  int64_t closures_through_walls = 0;  ///< refused: the scan's beams crossed the submap's walls
  int64_t closures_unconfirmed = 0;  ///< matched, but their chain broke before min_chain
  int64_t closures_rejected = 0;     ///< accepted by the matcher, taken out by the optimization
  int64_t optimizations = 0;
  int64_t corrections = 0;  ///< optimizations that moved the front end and re-rendered the map
};

class GraphBackend {
 public:
  /// grid: the geometry (size, origin, resolution) of the map rendered from the graph.
  GraphBackend(const GraphOptions& o, const OccupancyGrid& grid, const MapperOptions& mapper);
  /// A processed scan: its pose in the frame of the last correction, its beams in the robot frame.
  /// mapped: the front end drew it into its map (scans taken while turning fast are not, and are
  /// left out of the submaps and the rendered map the same way).
  void add_node(int64_t utime, const Pose2& pose, std::vector<BeamPoint> beams, bool mapped = true);
  /// After an optimization that moved the graph: the rigid transform that takes the front end's
  /// frame onto the optimized one (apply it to the front end's pose and particles), once.
  std::optional<Pose2> take_correction();
  /// Offline, at the end of a log: optimizes what is pending. True when the poses moved.
  bool finish();
  /// The map rendered from every node at its optimized pose.
  OccupancyGrid render() const;
  const GraphStats& stats() const { return stats_; }
  /// The nodes' times and optimized poses.
  std::vector<TimedPose> trajectory() const;
  const PoseGraph& graph() const { return graph_; }

 private:
  struct Node {
    int64_t utime = 0;
    std::vector<BeamPoint> beams;
    bool mapped = true;
  };
  struct Submap {
    int first = 0, last = 0;  ///< node range
    /// every node's pose when rendered (first..last); the first one is the grid's frame
    std::vector<Pose2> poses;
    double cx = 0, cy = 0;  ///< mean node position at render time
    OccupancyGrid grid;
  };
  /// A submap's run of consecutive consistent matches (min_chain).
  struct Chain {
    int last_node = -1, length = 0;
    Pose2 correction;                ///< graph frame -> where the last match put the robot
    std::vector<GraphEdge> pending;  ///< its closures, until the chain is long enough
  };
  void finish_submap(int first, int last);
  /// Adds submap s, moved with its first node since it was drawn, into g's log-odds.
  void draw_submap(OccupancyGrid& g, const Submap& s) const;
  void break_chain(int submap);
  /// One match of submap i at node n (its closure edge e): into its chain; true when
  /// closures were added to the graph.
  bool extend_chain(int i, int n, const GraphEdge& e);
  bool try_closures(int node);
  /// Shortest path length (m) in the graph from node n to every node, up to `limit` (beyond: inf).
  std::vector<double> graph_distances(int n, double limit) const;
  void add_edge(const GraphEdge& e);
  void link(const GraphEdge& e);  ///< into adjacent_
  void optimize();
  const SubmapMatcher& matcher(int submap);

  GraphOptions o_;
  int beams_kept_from_ = 0;  ///< nodes before this one have had their beams freed
  OccupancyGrid geometry_;
  Mapper mapper_;
  PoseGraph graph_;
  std::vector<Node> nodes_;
  Pose2 last_input_;  ///< the newest node's pose in the front end's frame (after corrections)
  std::vector<std::vector<std::pair<int, double>>> adjacent_;  ///< node -> (node, edge length)
  std::vector<Submap> submaps_;
  int submap_first_ = 0;
  bool new_closures_ = false;
  int last_optimized_node_ = -(1 << 30);
  Mapper submap_mapper_;
  std::vector<std::pair<int, std::unique_ptr<SubmapMatcher>>> matchers_;  ///< LRU, newest last
  std::optional<Pose2> correction_;
  std::map<int, Chain> chains_;
  GraphStats stats_;
};

}  // namespace mbot::slam
