// SLAM settings table (see slam_settings.hpp).
#include "slam/slam_settings.hpp"

namespace mbot::slam {

namespace {

/// The map's, the likelihood field's, the particle filter's and the scan matcher's parts.
settings::Fields model_fields(SlamOptions& o) {
  settings::Fields f;
  auto& m = o.mapper;
  auto& lf = o.field;
  auto& pf = o.pf;
  auto& mt = o.matcher;
  auto& gs = o.global_search;
  f.under("mapper")
      .num("hit", m.hit, "--hit", "log-odds added at a beam's end", 0, 127)
      .num("miss", m.miss, "--miss", "log-odds removed along a beam", 0, 127)
      .num("max_range", m.max_range, "--max-range",
           "m: beams mapped out to this (and scored, unless score_range)")
      .under("field")
      .num("sigma", lf.sigma, "--sigma", "m: likelihood field sigma", 1e-4, 10)
      .num("max_dist", lf.max_dist, "", "m: farther points score as if at max_dist")
      .num("occupied_threshold", lf.occupied_threshold, "", "log-odds above this are obstacles")
      .under("pf")
      .num("particles", pf.particles, "--particles", "particle count", 1, 1000000)
      .num("global_particles", pf.global_particles, "--global-particles",
           "random hypotheses of a global start the global search could not make (no wall hit)",
           1, 1000000)
      .num("k1", pf.k1, "--k1", "rotation noise std per rad of rotation", 0, 10)
      .num("k2", pf.k2, "--k2", "translation noise std per m of translation", 0, 10)
      .num("min_trans_std", pf.min_trans_std, "", "m: translation noise floor per update")
      .num("min_rot_std", pf.min_rot_std, "", "rad: rotation noise floor per update")
      .num("resample_ess", pf.resample_ess, "", "resample when ESS < this x N")
      .num("top_fraction", pf.top_fraction, "", "estimate from this share of the best particles")
      .choice("sensor", "--sensor", "sensor model",
              {{"field", "endcell"},
               [&pf] { return pf.sensor == SensorModel::kEndCell ? "endcell" : "field"; },
               [&pf](const std::string& s) {
                 pf.sensor = s == "endcell" ? SensorModel::kEndCell : SensorModel::kLikelihoodField;
               }})
      .num("beam_correlation", pf.beam_correlation, "--beam-correlation",
           "beams per independent measurement")
      .num("beam_stride", pf.beam_stride, "", "score every k-th beam", 1, 10000)
      .flag("augmented", pf.augmented, "", "augmented MCL (random particles when the fit drops)")
      .num("alpha_slow", pf.alpha_slow, "", "augmented MCL: slow average rate", 0, 1)
      .num("alpha_fast", pf.alpha_fast, "", "augmented MCL: fast average rate", 0, 1)
      .under("matcher")
      .num("window_xy", mt.window_xy, "--window-xy", "m: search half-width", 0, 10)
      .num("window_theta", mt.window_theta, "--window-theta", "rad: search half-width", 0, 3.2)
      .num("step_xy", mt.step_xy, "", "m: coarse search step", 1e-4, 1)
      .num("step_theta", mt.step_theta, "", "rad: coarse search step", 1e-5, 1)
      .num("gauss_newton_iterations", mt.gauss_newton_iterations, "", "refinement iterations", 0,
           1000)
      .num("min_inlier_fraction", mt.min_inlier_fraction, "",
           "share of points within 2 cells of an obstacle to accept a match")
      .num("max_points", mt.max_points, "", "beams used (evenly subsampled)", 1, 100000)
      .num("beam_correlation", mt.beam_correlation, "", "beams per independent measurement")
      .num("prior_xy", mt.prior_xy, "--prior-xy", "motion prior: position std at no motion (m)")
      .num("prior_xy_per_m", mt.prior_xy_per_m, "--prior-xy-per-m", "... added per m driven")
      .num("prior_theta", mt.prior_theta, "--prior-theta", "... heading std at no motion (rad)")
      .num("prior_theta_per_rad", mt.prior_theta_per_rad, "--prior-theta-per-rad",
           "... heading std added per rad turned")
      .flag("prior_in_refinement", mt.prior_in_refinement, "",
            "the Gauss-Newton refinement includes the motion prior (false: data term alone)")
      .under("global_search")
      .num("step_xy", gs.step_xy, "", "m between the positions a global start tries", 1e-3, 10)
      .num("step_theta", gs.step_theta, "", "rad between the headings a global start tries",
           1e-3, kPi)
      .num("max_beams", gs.max_beams, "", "beams scored in the global search", 1, 100000)
      .num("keep", gs.keep, "", "distinct global candidates refined by the scan matcher", 1, 10000)
      .num("max_poses", gs.max_poses, "", "poses the global search scores at most (coarser beyond)",
           1, 1e9)
      .under("");
  return f;
}

/// The pose-graph back end's part.
settings::Fields graph_fields(GraphOptions& g) {
  settings::Fields f;
  f.under("graph")
      .flag("enabled", g.enabled, "--graph", "pose-graph back end with loop closure (full SLAM)")
      .num("submap_scans", g.submap_scans, "", "processed scans per submap", 2, 1e6)
      .num("closure_every", g.closure_every, "", "try a loop closure at every k-th node", 1, 1e6)
      .num("search_radius", g.search_radius, "", "m: submaps this close are tried")
      .num("skip_recent_nodes", g.skip_recent_nodes, "",
           "submaps holding one of the last N nodes are not tried", 0, 1e9)
      .num("max_submaps_per_try", g.max_submaps_per_try, "", "nearest submaps tried", 1, 1000)
      .num("submap_max_range", g.submap_max_range, "", "m: beams drawn into submaps (0: all)")
      .num("optimize_every_nodes", g.optimize_every_nodes, "",
           "optimize new closures at most once per this many nodes", 1, 1e9)
      .num("min_shift", g.min_shift, "",
           "m: an optimization moving no node more leaves the map as it is")
      .num("matcher_cache", g.matcher_cache, "", "submaps kept prepared for matching", 1, 1e6)
      .flag("render_from_submaps", g.render_from_submaps, "",
            "a corrected map from the submaps at their optimized poses (false: every scan again)")
      .num("odom_sigma_xy", g.odom_sigma_xy, "", "m: sequential edge std")
      .num("odom_sigma_xy_per_m", g.odom_sigma_xy_per_m, "", "... added per m")
      .num("odom_sigma_theta", g.odom_sigma_theta, "", "rad: sequential edge heading std")
      .num("odom_sigma_theta_per_rad", g.odom_sigma_theta_per_rad, "", "... added per rad")
      .num("closure_sigma_xy", g.closure_sigma_xy, "", "m: loop-closure edge std")
      .num("closure_sigma_theta", g.closure_sigma_theta, "", "rad: loop-closure heading std")
      .num("drift_xy", g.drift_xy, "", "m: loop-closure window floor (the drift possible)")
      .num("drift_xy_per_m", g.drift_xy_per_m, "", "... plus this share of the path in between")
      .num("drift_theta", g.drift_theta, "", "rad: heading window floor")
      .num("drift_theta_per_m", g.drift_theta_per_m, "", "rad per m of path in between")
      .num("min_chain", g.min_chain, "",
           "consecutive consistent matches of a submap before they become closures", 1, 1000)
      .num("chain_gap_nodes", g.chain_gap_nodes, "", "nodes: ... at most this far apart", 1,
           100000)
      .num("chain_xy", g.chain_xy, "", "m: consecutive matches agree this closely")
      .num("chain_theta", g.chain_theta, "", "rad: ... in heading")
      .num("window_xy", g.match.window_xy, "", "m: loop-closure search half-width", 0, 100)
      .num("window_theta", g.match.window_theta, "", "rad: loop-closure search half-width", 0, 3.2)
      .num("depth", g.match.depth, "", "branch and bound levels", 0, 10)
      .num("min_score", g.match.min_score, "", "loop closure: mean score to accept", 0, 1)
      .num("ambiguity_ratio", g.match.ambiguity_ratio, "",
           "a second peak at this share of the best makes a closure ambiguous", 0, 1)
      .num("exclusion_xy", g.match.exclusion_xy, "", "m: what counts as the same peak")
      .num("exclusion_theta", g.match.exclusion_theta, "", "rad: ... in heading")
      .num("unknown_score", g.match.unknown_score, "",
           "score of a point in a cell the submap never observed", 0, 1)
      .flag("require_free_at_pose", g.match.require_free_at_pose, "",
            "a closure's pose must be on a cell the submap observed as free")
      .num("max_through_walls", g.match.max_through_walls, "",
           "a closure whose beams cross the submap's walls more often is refused", 0, 1)
      .num("wall_log_odds", g.match.wall_log_odds, "", "a submap cell this occupied is a wall", 1,
           127)
      .num("through_margin", g.match.through_margin, "",
           "m: the end of a beam not checked for walls")
      .num("huber_scale", g.graph.huber_scale, "", "robust loss scale (stds)")
      .num("reject_sigma", g.graph.reject_sigma, "",
           "closures still this far off after optimizing are removed (0: keep)")
      .under("");
  return f;
}

}  // namespace

settings::Fields slam_fields(SlamOptions& o) {
  settings::Fields f;
  f.choice("mode", "--mode", "full, mapping or localization",
           {mode_names(), [&o] { return std::string(mode_name(o.mode)); },
            [&o](const std::string& s) { o.mode = parse_mode(s); }})
      .flag("scan_matching", o.scan_matching, "--no-scan-matching",
            "scan-matched proposal (the flag: plain odometry proposal)", true)
      .num("proposal_inflation", o.proposal_inflation, "--proposal-inflation",
           "scale of the scan match covariance the particles are drawn from")
      .num("map_max_turn", o.map_max_turn, "--map-max-turn",
           "rad: scans turning more than this are not mapped (0: map every scan)")
      .num("freeze_after_scans", o.freeze_after_scans, "--freeze-after-scans",
           "freeze the cells the first N scans observed well (0: never; anchors home)", 0, 1e9)
      .num("freeze_min_abs", o.freeze_min_abs, "", "|log-odds| of a cell to freeze", 0, 127)
      .num("home_relocalize_radius", o.home_relocalize_radius, "--home-relocalize",
           "m: within this of the start, also match against the frozen home map alone and move "
           "onto it (needs freeze_after_scans; 0: off)")
      .num("home_relocalize_min_inliers", o.home_relocalize_min_inliers, "",
           "share of beams on frozen walls for a home relocalization")
      .num("map_size_x", o.map_size_x, "", "m: map width")
      .num("map_size_y", o.map_size_y, "", "m: map height")
      .num("map_origin_x", o.map_origin_x, "", "m: map origin (lower left corner)")
      .num("map_origin_y", o.map_origin_y, "", "m: map origin (lower left corner)")
      .setter(
          "--map-size", "m: square map of this side, centered on the start",
          [&o](double s) {
            o.map_size_x = o.map_size_y = s;
            o.map_origin_x = o.map_origin_y = -s / 2;
          },
          1e-3, 1e5)
      .num("resolution", o.resolution, "--resolution", "m: map cell size")
      .num("field_window", o.field_window, "", "m: side of the local likelihood field (0: whole)")
      .num("score_range", o.score_range, "--score-range",
           "m: beams scored out to this, mapped out to mapper.max_range (0: the mapper's)")
      .num("field_rebuild_every", o.field_rebuild_every, "",
           "processed scans between rebuilds of the field", 1, 1e9)
      .num("field_rebuild_dist", o.field_rebuild_dist, "",
           "m: rebuild anyway this far from its center")
      .num("update_min_xy", o.update_min_xy, "--update-min-xy",
           "m: process a scan after this much translation")
      .num("update_min_theta", o.update_min_theta, "--update-min-theta",
           "rad: ... or this much rotation")
      .num("angle_sign", o.angle_sign, "", "beam angle convention (course lidar_t: -1)", -1, 1)
      .num("min_range", o.min_range, "", "m: shorter beams are dropped")
      .flag("global_localization", o.global_localization, "--global",
            "global localization (particles over the free space)")
      .num("seed", o.seed, "--seed", "random seed");
  const auto model = model_fields(o);
  for (const auto& part : model.list()) f.add(part);
  const auto graph = graph_fields(o.graph);
  for (const auto& part : graph.list()) f.add(part);
  return f;
}

}  // namespace mbot::slam
