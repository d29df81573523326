// SLAM settings table (see slam_settings.hpp).
#include "slam/slam_settings.hpp"

namespace mbot::slam {

namespace {

settings::Fields mapper_fields(MapperOptions& o) {
  settings::Fields f;
  f.num("hit", o.hit, "--hit", "log-odds added at a beam's end")
      .num("miss", o.miss, "--miss", "log-odds removed along a beam")
      .num("max_range", o.max_range, "--max-range",
           "m: maximum usable range (mapping and scoring)");
  return f;
}

settings::Fields pf_fields(PfOptions& o) {
  settings::Fields f;
  f.num("particles", o.particles, "--particles", "particle count", 1, 1000000)
      .num("k1", o.k1, "--k1", "rotation noise std per rad of rotation")
      .num("k2", o.k2, "--k2", "translation noise std per m of translation")
      .num("min_trans_std", o.min_trans_std, "", "m: translation noise floor per update")
      .num("min_rot_std", o.min_rot_std, "", "rad: rotation noise floor per update")
      .num("resample_ess", o.resample_ess, "", "resample when ESS < this x N")
      .num("top_fraction", o.top_fraction, "", "estimate from this share of the best particles")
      .choice("sensor", "--sensor", "sensor model",
              {{"field", "endcell"},
               [&o] { return o.sensor == SensorModel::kEndCell ? "endcell" : "field"; },
               [&o](const std::string& s) {
                 o.sensor = s == "endcell" ? SensorModel::kEndCell : SensorModel::kLikelihoodField;
               }})
      .num("beam_correlation", o.beam_correlation, "--beam-correlation",
           "beams per independent measurement")
      .num("beam_stride", o.beam_stride, "", "score every k-th beam", 1, 10000)
      .flag("augmented", o.augmented, "", "augmented MCL (random particles when the fit drops)")
      .num("alpha_slow", o.alpha_slow, "", "augmented MCL: slow average rate")
      .num("alpha_fast", o.alpha_fast, "", "augmented MCL: fast average rate");
  return f;
}

settings::Fields field_fields(FieldOptions& o) {
  settings::Fields f;
  f.num("sigma", o.sigma, "--sigma", "m: likelihood field sigma")
      .num("max_dist", o.max_dist, "", "m: farther points score as if at max_dist")
      .num("occupied_threshold", o.occupied_threshold, "", "log-odds above this are obstacles");
  return f;
}

settings::Fields matcher_fields(MatcherOptions& o) {
  settings::Fields f;
  f.num("window_xy", o.window_xy, "--window-xy", "m: search half-width")
      .num("window_theta", o.window_theta, "--window-theta", "rad: search half-width")
      .num("step_xy", o.step_xy, "", "m: coarse search step")
      .num("step_theta", o.step_theta, "", "rad: coarse search step")
      .num("gauss_newton_iterations", o.gauss_newton_iterations, "", "refinement iterations", 0,
           1000)
      .num("min_inlier_fraction", o.min_inlier_fraction, "",
           "share of points within 2 cells of an obstacle to accept a match")
      .num("max_points", o.max_points, "", "beams used (evenly subsampled)", 1, 100000)
      .num("beam_correlation", o.beam_correlation, "", "beams per independent measurement")
      .num("prior_xy", o.prior_xy, "--prior-xy", "motion prior: position std at no motion (m)")
      .num("prior_xy_per_m", o.prior_xy_per_m, "--prior-xy-per-m",
           "motion prior: position std added per m driven")
      .num("prior_theta", o.prior_theta, "--prior-theta",
           "motion prior: heading std at no motion (rad)")
      .num("prior_theta_per_rad", o.prior_theta_per_rad, "--prior-theta-per-rad",
           "motion prior: heading std added per rad turned")
      .flag("prior_in_refinement", o.prior_in_refinement, "",
            "the Gauss-Newton refinement includes the motion prior (false: data term alone)");
  return f;
}

}  // namespace

settings::Fields slam_fields(SlamOptions& o) {
  settings::Fields f;
  f.choice("mode", "--mode", "full, mapping or localization",
           {{"full", "mapping", "localization"},
            [&o] { return std::string(mode_name(o.mode)); },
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
      .num("seed", o.seed, "--seed", "random seed")
      .nest("mapper", mapper_fields(o.mapper))
      .nest("pf", pf_fields(o.pf))
      .nest("field", field_fields(o.field))
      .nest("matcher", matcher_fields(o.matcher));
  return f;
}

}  // namespace mbot::slam
