// Planning settings tables (see planning_settings.hpp).
#include "planning/planning_settings.hpp"

namespace mbot::planning {

settings::Fields exploration_fields(ExplorationOptions& o) {
  settings::Fields f;
  f.num("robot_radius", o.robot_radius, "--robot-radius", "m: planning radius", 0.01, 2.0)
      .num("proximity_weight", o.proximity_weight, "", "obstacle-proximity cost weight", 0, 1e6)
      .num("band", o.band, "", "m: proximity cost band", 1e-3, 10)
      .num("exponent", o.exponent, "", "proximity cost exponent", 1e-3, 100)
      .num("min_frontier_cells", o.min_frontier_cells, "--min-frontier",
           "cells: smaller frontiers are ignored", 1, 100000)
      .num("size_weight", o.size_weight, "", "m of travel a frontier cell is worth", 0, 100)
      .num("home_tolerance", o.home_tolerance, "--home-tolerance",
           "m: home reached, on the SLAM pose", 0.001, 1.0)
      .num("reach_tolerance", o.reach_tolerance, "", "m: frontier goal reached", 0.001, 10)
      .num("clearance_margin", o.clearance_margin, "", "m kept beyond the radius (paths)", 0, 1)
      .num("view_margin", o.view_margin, "", "m kept beyond the radius (frontier goals)", 0, 1)
      .num("progress_timeout_s", o.progress_timeout_s, "--progress-timeout",
           "s without progress toward a frontier: blacklist it", 0.1, 1e6)
      .num("resend_after_s", o.resend_after_s, "",
           "s without progress: send the path again, from where the robot is", 0.1, 1e6)
      .num("progress_step", o.progress_step, "", "m the rest of the path must shrink", 0.001, 10)
      .num("same_target_radius", o.same_target_radius, "", "m: the same frontier goal", 0, 10)
      .num("init_time_s", o.init_time_s, "", "s of looking around at the start", 0, 100)
      .num("replan_period_s", o.replan_period_s, "", "s between replans", 0.01, 100)
      .num("blacklist_radius", o.blacklist_radius, "", "m around a given-up frontier", 0, 10)
      .flag("retry_no_progress", o.retry_no_progress, "",
            "give frontiers blacklisted for no progress one more try before going home")
      .num("max_time_s", o.max_time_s, "--max-time", "s before FAILED", 1, 1e7)
      .num("update_period_s", o.update_period_s, "--period", "s between updates", 0.05, 10.0);
  return f;
}

settings::Fields planner_fields(PlannerOptions& o) {
  settings::Fields f;
  f.num("robot_radius", o.robot_radius, "--robot-radius",
        "m: cells nearer to an obstacle are blocked", 0.0, 2.0)
      .flag("unknown_free", o.unknown_free, "--unknown-free", "plan through unknown cells")
      .num("proximity_weight", o.proximity_weight, "--proximity-weight",
           "obstacle-proximity cost weight (0: off)", 0, 1e6)
      .num("band", o.band, "--band", "m: proximity cost band", 1e-6, 10)
      .num("exponent", o.exponent, "--exponent", "proximity cost exponent", 1e-6, 100)
      .num("start_snap", o.start_snap, "--start-snap",
           "m: how far a start in collision may be moved", 0.0, 1.0)
      .num("clearance_margin", o.clearance_margin, "--clearance-margin",
           "m beyond the robot radius that path simplification keeps", 0.0, 1.0);
  return f;
}

}  // namespace mbot::planning
