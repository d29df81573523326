// The mission state machine: start, localization, waypoints, home and the planning helper
// (task_machine.hpp); the pallet states are in task_machine_pallets.cpp.
#include "mission/task_machine.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace mbot::mission {

const char* mission_state_name(MissionState s) {
  switch (s) {
    case MissionState::kExplore:
      return "explore";
    case MissionState::kLocalize:
      return "localize";
    case MissionState::kNavigate:
      return "navigate";
    case MissionState::kSearch:
      return "search";
    case MissionState::kApproach:
      return "approach";
    case MissionState::kPick:
      return "pick";
    case MissionState::kCarry:
      return "carry";
    case MissionState::kPlace:
      return "place";
    case MissionState::kBackOut:
      return "back_out";
    case MissionState::kHome:
      return "home";
    case MissionState::kDone:
      return "done";
    case MissionState::kFailed:
      return "failed";
  }
  return "?";
}

settings::Fields task_machine_fields(TaskMachineOptions& o) {
  settings::Fields f;
  f.num("goal_tolerance_m", o.goal_tolerance_m, "--goal-tolerance",
        "m: a path's end this close to its goal is reached", 0.001, 1)
      .num("max_replans", o.max_replans, "--max-replans", "plans per goal before failing", 1, 100)
      .num("replan_wait_s", o.replan_wait_s, "--replan-wait", "s between attempts without a path",
           0, 60)
      .num("localize_w", o.localize_w, "--localize-w", "rad/s turning in place to localize", 0.05,
           3)
      .num("localized_spread_m", o.localized_spread_m, "--localized-spread",
           "m: particle spread below which the pose is trusted", 0.001, 5)
      .num("localized_min_fit", o.localized_min_fit, "--localized-min-fit",
           "inlier fraction of the scan at a trusted pose", 0, 1)
      .num("restart_turns", o.restart_turns, "--restart-turns",
           "full turns without a trusted pose before localization restarts", 1, 100)
      .num("localize_timeout_s", o.localize_timeout_s, "--localize-timeout",
           "s of turning before localization has failed", 1, 1e4)
      .num("lost_spread_m", o.lost_spread_m, "--lost-spread",
           "m: particle spread above which localization is lost", 0.01, 10)
      .num("lost_fit", o.lost_fit, "--lost-fit",
           "inlier fraction of the scan below which localization is lost", 0, 1)
      .num("max_relocalizations", o.max_relocalizations, "--max-relocalizations",
           "times a lost localization is recovered on the way to one goal", 0, 100)
      .num("search_spacing_m", o.search_spacing_m, "--search-spacing",
           "m between viewpoints when searching the whole map (task 4)", 0.2, 10)
      .num("look_range_m", o.look.range_m, "--look-range",
           "m: task 4's search counts a pallet this close in the camera's view as found", 0.1, 10)
      .num("look_half_angle_deg", o.look.half_angle_deg, "--look-half-angle",
           "deg each side of the heading that the search counts as looked at", 1, 90)
      .num("search_w", o.search_w, "--search-w", "rad/s looking around at a viewpoint", 0.05, 3)
      .num("staging_m", o.staging_m, "--staging", "m from the face where the pick starts", 0.2, 3)
      .num("approach_margin_m", o.approach_margin_m, "--approach-margin",
           "m beyond the robot radius kept along a pallet's approach line", 0, 1)
      .num("body_radius", o.body_radius, "--body-radius", "m from the axle to the front", 0.01, 1)
      .num("carry_radius", o.carry_radius, "--carry-radius",
           "m: footprint radius with a pallet on the forks", 0.05, 2)
      .num("backout_m", o.backout_m, "--backout", "m backed out after a place or a failed pick",
           0.0, 2)
      .num("backout_v", o.backout_v, "--backout-v", "m/s backing out", 0.01, 0.5)
      .num("place_leg_m", o.place_leg_m, "--place-leg", "m of straight final leg onto a spot", 0, 2)
      .num("stack_short_m", o.stack_short_m, "--stack-short",
           "m short of a stack's centre a pallet is put on it", -0.1, 0.1)
      .num("place_align_m", o.place_align_m, "--place-align",
           "m: before a pallet is put down the robot creeps along its heading to this close to "
           "the carry path's end",
           0.001, 0.1)
      .num("place_align_v", o.place_align_v, "--place-align-v", "m/s creeping before a place",
           0.005, 0.2)
      .num("release_mm", o.release_mm, "--release-mm",
           "mm the forks go down to, leaving a pallet on a stack", 0, 200)
      .num("min_lift_n", o.min_lift_n, "--min-lift", "N on the forks that means a pallet is on", 0,
           100)
      .num("max_pick_attempts", o.max_pick_attempts, "--max-pick-attempts",
           "picks of one pallet before failing", 1, 100)
      .num("pallet_moved_m", o.pallet_moved_m, "--pallet-moved",
           "m the pallet estimate moves before the approach is planned again", 0.01, 5)
      .num("pallet_turned_deg", o.pallet_turned_deg, "--pallet-turned",
           "deg the pallet estimate turns before the approach is planned again (its opening "
           "faces point elsewhere)",
           1, 180);
  return f;
}

TaskMachine::TaskMachine(const TaskSpec& task, const TaskMachineOptions& o, const Pose2& home,
                         std::vector<sim::Zone> zones)
    : task_(task), o_(o), home_(home), zones_(std::move(zones)) {
  CoverageOptions look = o.look;
  look.wall = static_cast<int8_t>(std::clamp(o.planner.grid().occupied_threshold, -128, 127));
  coverage_ = CameraCoverage(look);
}

void TaskMachine::set_map(const OccupancyGrid& map) { map_ = map; }

std::optional<forklift::PickState> TaskMachine::pick_state() const {
  if (!pick_ || state_ != MissionState::kPick) return std::nullopt;
  return pick_->state();
}

void TaskMachine::enter(MissionState s, const MachineInputs& in, const std::string& why) {
  state_ = s;
  state_t0_ = in.t_s;
  turned_ = 0;
  last_theta_ = in.odom.theta;
  reset_goal();
  log_.push_back(fmt::format("{:.1f} s: {}: {}", in.t_s, mission_state_name(s), why));
}

void TaskMachine::note(double t_s, const std::string& what) {
  log_.push_back(fmt::format("{:.1f} s: {}", t_s, what));
}

void TaskMachine::fail(const MachineInputs& in, const std::string& why) {
  failure_ = fmt::format("{} ({})", why, mission_state_name(state_));
  enter(MissionState::kFailed, in, why);
}

void TaskMachine::after_start(const MachineInputs& in) {
  switch (task_.kind) {
    case TaskKind::kNavigate:
      enter(MissionState::kNavigate, in, fmt::format("{} waypoints", task_.waypoints.size()));
      break;
    case TaskKind::kDeliver:
      enter(MissionState::kSearch, in, "looking for the pallet in the search region");
      break;
    case TaskKind::kExplore:
      enter(MissionState::kExplore, in, "exploring, then home");
      break;
    case TaskKind::kWarehouse:
      enter(MissionState::kExplore, in, "exploring; every pallet seen is remembered");
      break;
  }
}

MachineOutput TaskMachine::step(const MachineInputs& in) {
  MachineOutput out;
  now_s_ = in.t_s;
  if (!started_) {
    started_ = true;
    if (task_.start_known) {
      after_start(in);
    } else {
      resume_ = MissionState::kLocalize;
      enter(MissionState::kLocalize, in, "start unknown: global localization, turning in place");
    }
  }
  turned_ += std::abs(angle_diff(in.odom.theta, last_theta_));
  last_theta_ = in.odom.theta;
  if (check_lost(in)) {
    out.direct = true;
    return out;
  }
  switch (state_) {
    case MissionState::kExplore:  // the exploration drives
      step_explore(in);
      break;
    case MissionState::kLocalize:
      step_localize(in, out);
      break;
    case MissionState::kNavigate:
      step_navigate(in, out);
      break;
    case MissionState::kSearch:
      step_search(in, out);
      break;
    case MissionState::kApproach:
      step_approach(in, out);
      break;
    case MissionState::kPick:
      step_pick(in, out);
      break;
    case MissionState::kCarry:
      step_carry(in, out);
      break;
    case MissionState::kPlace:
      step_place(in, out);
      break;
    case MissionState::kBackOut:
      step_backout(in, out);
      break;
    case MissionState::kHome:
      switch (go_to(in, out, home_, false, false)) {
        case Go::kReached:
          enter(MissionState::kDone, in, "home");
          break;
        case Go::kFailed:
          fail(in, "cannot get home: " + last_reason_);
          break;
        case Go::kGoing:
          break;
      }
      break;
    case MissionState::kDone:
    case MissionState::kFailed:
      out.direct = true;
      break;
  }
  if (state_ == MissionState::kDone || state_ == MissionState::kFailed) {
    out.direct = true;
    out.v = out.w = 0;
  }
  return out;
}

bool TaskMachine::check_lost(const MachineInputs& in) {
  const bool guided = state_ == MissionState::kNavigate || state_ == MissionState::kApproach ||
                      state_ == MissionState::kCarry || state_ == MissionState::kHome ||
                      (state_ == MissionState::kSearch && !looking_);
  const bool unfit = in.fit > 0 && in.fit < o_.lost_fit;
  if (!guided || !in.have_pose || (in.spread_m <= o_.lost_spread_m && !unfit)) return false;
  const std::string why = fmt::format("spread {:.2f} m, fit {:.2f}", in.spread_m, in.fit);
  if (++relocalizations_ > o_.max_relocalizations) {
    fail(in, fmt::format("localization lost ({}) more than {} times", why,
                         o_.max_relocalizations));
    return true;
  }
  resume_ = state_;
  enter(MissionState::kLocalize, in,
        fmt::format("localization lost ({}): turning in place", why));
  return true;
}

void TaskMachine::step_localize(const MachineInputs& in, MachineOutput& out) {
  out.direct = true;
  out.w = o_.localize_w;
  const bool converged = in.have_pose && in.spread_m <= o_.localized_spread_m &&
                         in.fit >= o_.localized_min_fit && turned_ >= 2 * kPi;
  if (converged) {
    out.w = 0;
    if (resume_ == MissionState::kLocalize) {
      home_ = in.pose;
      log_.push_back(fmt::format("{:.1f} s: localized at ({:.2f}, {:.2f}, {:.0f} deg)", in.t_s,
                                 in.pose.x, in.pose.y, in.pose.theta * 180 / kPi));
      after_start(in);
    } else {
      enter(resume_, in, "localized again");
    }
    return;
  }
  if (turned_ >= 2 * kPi * o_.restart_turns) {
    out.restart_localization = true;
    turned_ = 0;
    log_.push_back(
        fmt::format("{:.1f} s: no pose the scans fit (spread {:.2f} m, fit {:.2f}) after "
                    "{} turns: global localization again",
                    in.t_s, in.spread_m, in.fit, o_.restart_turns));
  }
  if (in.t_s - state_t0_ > o_.localize_timeout_s)
    fail(in, fmt::format("localization did not converge in {:.0f} s (spread {:.2f} m)",
                         o_.localize_timeout_s, in.spread_m));
}

void TaskMachine::step_navigate(const MachineInputs& in, MachineOutput& out) {
  if (waypoint_ >= static_cast<int>(task_.waypoints.size())) {
    enter(MissionState::kHome, in, "all waypoints visited");
    return;
  }
  const Pose2& g = task_.waypoints[waypoint_];
  switch (go_to(in, out, g, false, false)) {
    case Go::kReached:
      log_.push_back(fmt::format("{:.1f} s: waypoint {} reached at ({:.3f}, {:.3f})", in.t_s,
                                 waypoint_ + 1, in.pose.x, in.pose.y));
      ++waypoint_;
      reset_goal();
      break;
    case Go::kFailed:
      fail(in, fmt::format("cannot reach waypoint {} ({:.2f}, {:.2f}): {}", waypoint_ + 1, g.x, g.y,
                           last_reason_));
      break;
    case Go::kGoing:
      break;
  }
}

std::vector<Pose2> stop_short(std::vector<Pose2> path, const Pose2& goal, double d) {
  auto dist = [&](const Pose2& p) { return std::hypot(p.x - goal.x, p.y - goal.y); };
  int i = static_cast<int>(path.size()) - 1;
  while (i >= 0 && dist(path[i]) < d) --i;
  if (i < 0) i = 0;
  Pose2 end = path[i];
  if (i + 1 < static_cast<int>(path.size()) && dist(path[i]) >= d) {
    // solve |a + s (b - a) - goal| = d for s in [0, 1]
    const Pose2 &a = path[i], &b = path[i + 1];
    const double ex = b.x - a.x, ey = b.y - a.y, fx = a.x - goal.x, fy = a.y - goal.y;
    const double A = ex * ex + ey * ey, B = 2 * (ex * fx + ey * fy), C = fx * fx + fy * fy - d * d;
    const double disc = std::max(0.0, B * B - 4 * A * C);
    const double s = A > 1e-12 ? std::clamp((-B - std::sqrt(disc)) / (2 * A), 0.0, 1.0) : 0.0;
    end = {a.x + s * ex, a.y + s * ey, 0};
  }
  path.resize(i + 1);
  end.theta = std::atan2(goal.y - end.y, goal.x - end.x);
  if (path.size() == 1 && distance(path[0], end) < 1e-9) {
    path.push_back(end);  // turn in place to face the goal
  } else if (distance(path.back(), end) > 1e-9) {
    path.push_back(end);
  } else {
    path.back() = end;
  }
  return path;
}

TaskMachine::Go TaskMachine::go_to(const MachineInputs& in, MachineOutput& out, const Pose2& goal,
                                   bool carrying, bool heading, double short_m) {
  if (!goal_active_ || distance(goal, goal_) > 1e-6) {
    goal_active_ = true, path_sent_ = false, attempts_ = 0;
    goal_ = goal;
    next_try_t_ = in.t_s;
  }
  if (path_sent_) {
    if (!in.path_done) return Go::kGoing;
    if (distance(in.pose, reach_) <= o_.goal_tolerance_m) {
      goal_active_ = false;
      relocalizations_ = 0;  // the budget is per goal: a patrol's losses hours apart are not one
      return Go::kReached;
    }
    last_reason_ = fmt::format("path followed but {:.3f} m short", distance(in.pose, reach_));
    path_sent_ = false;
  }
  out.direct = true;  // stand still until a path is sent
  if (in.t_s < next_try_t_ || !in.have_pose || !map_) return Go::kGoing;
  if (attempts_ >= o_.max_replans) return Go::kFailed;
  ++attempts_;
  planning::PlannerOptions po = o_.planner;
  if (carrying) {
    po.robot_radius = std::max(po.robot_radius, o_.carry_radius);
    po.start_snap = std::max(po.start_snap, o_.carry_radius);
  }
  planning::PlanningServer ps(po);
  ps.set_map(painted_map(carrying));
  ps.set_pose(in.pose);
  auto a = ps.plan(goal, "the map", "the pose");
  if (!a.found) {
    last_reason_ = a.reason;
    next_try_t_ = in.t_s + o_.replan_wait_s;
    log_.push_back(
        fmt::format("{:.1f} s: no path to ({:.2f}, {:.2f}): {}", in.t_s, goal.x, goal.y, a.reason));
    return attempts_ >= o_.max_replans ? Go::kFailed : Go::kGoing;
  }
  if (short_m > 0) a.path = stop_short(std::move(a.path), goal, short_m);
  if (final_leg_) a.path.push_back(*final_leg_);
  const size_t n = a.path.size();
  if (!heading && short_m <= 0 && n >= 2)
    a.path[n - 1].theta =
        std::atan2(a.path[n - 1].y - a.path[n - 2].y, a.path[n - 1].x - a.path[n - 2].x);
  reach_ = a.path.back();
  out.direct = false;
  out.new_path = true;
  out.path = a.path;
  plan_ = a.path;
  path_sent_ = true;
  return Go::kGoing;
}

}  // namespace mbot::mission
