// The mission state machine's pallet states: search, approach, pick, carry, place, back out
// (task_machine.hpp).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "mission/task_machine.hpp"
#include "planning/astar.hpp"

namespace mbot::mission {

namespace {

// Calls f(cx, cy) for every cell of the pallet's footprint grown by margin.
template <typename F>
void for_footprint(const OccupancyGrid& g, const KnownPallet& p, double half_x, double half_y,
                   double margin, F&& f) {
  const double hx = half_x + margin, hy = half_y + margin, r = std::hypot(hx, hy);
  const double c = std::cos(p.pose.theta), s = std::sin(p.pose.theta);
  for (int cy = g.cell_y(p.pose.y - r); cy <= g.cell_y(p.pose.y + r); ++cy) {
    for (int cx = g.cell_x(p.pose.x - r); cx <= g.cell_x(p.pose.x + r); ++cx) {
      if (!g.in_bounds(cx, cy)) continue;
      const double dx = g.center_x(cx) - p.pose.x, dy = g.center_y(cy) - p.pose.y;
      const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
      if (std::abs(lx) <= hx && std::abs(ly) <= hy) f(cx, cy);
    }
  }
}

// Marks the pallet's footprint (grown by margin) occupied.
void paint_pallet(OccupancyGrid& g, const KnownPallet& p, double half_x, double half_y,
                  double margin) {
  for_footprint(g, p, half_x, half_y, margin, [&](int cx, int cy) { g.at(cx, cy) = 127; });
}

// m from `at` to the pallet's footprint (0 inside it).
double footprint_distance(const KnownPallet& p, const Pose2& at) {
  const forklift::PalletGeometry geom;
  const Pose2 l = relative(p.pose, at);  // the robot in the pallet's frame
  return std::hypot(std::max(0.0, std::abs(l.x) - geom.size_x / 2),
                    std::max(0.0, std::abs(l.y) - geom.size_y / 2));
}

}  // namespace

OccupancyGrid TaskMachine::painted_map(bool carrying) const {
  return painted_except(carrying ? target_id_ : -1);
}

OccupancyGrid TaskMachine::painted_except(int id) const {
  OccupancyGrid g = *map_;
  const forklift::PalletGeometry geom;
  for (const auto& p : known_)
    if (p.id != id) paint_pallet(g, p, geom.size_x / 2, geom.size_y / 2, 0.02);
  return g;
}

OccupancyGrid TaskMachine::explore_map(const Pose2& robot) const {
  OccupancyGrid g = painted_map(false);
  const forklift::PalletGeometry geom;
  const double r = o_.planner.robot_radius, keep = 2 * r + 0.05;
  const double grow = sweep_reach() - r;  // the planner keeps r from the grown footprint
  if (grow <= 0.02) return g;
  const int8_t wall = static_cast<int8_t>(o_.planner.grid().occupied_threshold);
  const int n = static_cast<int>(std::ceil(keep / g.resolution));
  const auto wall_near = [&](int cx, int cy) {
    for (int y = cy - n; y <= cy + n; ++y)
      for (int x = cx - n; x <= cx + n; ++x)
        if (map_->in_bounds(x, y) && map_->at(x, y) > wall &&
            std::hypot(x - cx, y - cy) * g.resolution <= keep)
          return true;
    return false;
  };
  for (const auto& p : known_) {
    // the robot drives away first; home stays open
    if (std::min(footprint_distance(p, robot), footprint_distance(p, home_)) < sweep_reach())
      continue;
    for_footprint(g, p, geom.size_x / 2, geom.size_y / 2, grow, [&](int cx, int cy) {
      if (g.at(cx, cy) != 127 && !wall_near(cx, cy)) g.at(cx, cy) = 127;
    });
  }
  return g;
}

bool TaskMachine::wants_frames() const {
  const auto st = state_;
  return task_.kind != TaskKind::kNavigate &&
         (st == MissionState::kLocalize || st == MissionState::kSearch ||
          st == MissionState::kExplore || st == MissionState::kApproach ||
          st == MissionState::kPick);
}

void TaskMachine::observe(const forklift::FrameResult& frame, const Pose2& odom_at_image,
                          const std::optional<Pose2>& pose_at_image, int64_t utime) {
  const bool holding =
      state_ == MissionState::kCarry || state_ == MissionState::kPlace ||
      (state_ == MissionState::kPick && pick_ && pick_->state() >= forklift::PickState::kInsert);
  if (pose_at_image && map_) coverage_.mark(*map_, *pose_at_image);
  for (const auto& o : frame.pallets) {
    if (!pose_at_image || o.range_m > 2.5) continue;
    if (holding && o.pallet_id == target_id_) continue;
    const Pose2 m = compose(*pose_at_image, o.in_robot);
    auto it = std::find_if(known_.begin(), known_.end(),
                           [&](const KnownPallet& k) { return k.id == o.pallet_id; });
    if (it == known_.end()) {
      known_.push_back({o.pallet_id, m, 1, false});
      log_.push_back(fmt::format("{:.1f} s: pallet {} seen at ({:.2f}, {:.2f}), {:.1f} m away",
                                 now_s_, o.pallet_id, m.x, m.y, o.range_m));
      continue;
    }
    if (it->delivered) continue;
    const double w = std::max(0.3, 1.0 / (it->seen + 1));
    it->pose.x += w * (m.x - it->pose.x);
    it->pose.y += w * (m.y - it->pose.y);
    // the tags name the faces: the yaw is the pallet frame's, not modulo the square's 90 deg
    it->pose.theta = wrap_angle(it->pose.theta + w * angle_diff(m.theta, it->pose.theta));
    ++it->seen;
  }
  if (state_ != MissionState::kPick || !pick_) return;
  forklift::PalletGeometry g;
  g.default_tags(target_id_);
  const forklift::PalletObservation* mine = nullptr;
  for (const auto& o : frame.pallets)
    if (o.pallet_id == target_id_) mine = &o;
  bool large = false;
  for (const auto& t : frame.tags)
    large = large || t.id == 10 * g.tags[0] || t.id == 10 * g.tags[2];
  pick_->observe(mine, large, odom_at_image, utime);
  if (mine && pose_at_image && pick_->state() < forklift::PickState::kInsert) {
    sightings_.push_back(compose(*pose_at_image, mine->in_robot));
    if (sightings_.size() > 5) sightings_.erase(sightings_.begin());
  }
}

KnownPallet* TaskMachine::target(const Pose2& from) {
  for (auto& p : known_)
    if (p.id == target_id_ && !p.delivered) return &p;
  KnownPallet* best = nullptr;
  for (auto& p : known_) {
    if (p.delivered || p.seen < 2) continue;
    if (!best || std::hypot(p.pose.x - from.x, p.pose.y - from.y) <
                     std::hypot(best->pose.x - from.x, best->pose.y - from.y))
      best = &p;
  }
  if (best) target_id_ = best->id;
  return best;
}

int TaskMachine::expected_pallets() const { return task_.pallet_count; }

int TaskMachine::spot_index() const {
  const int stack = std::max(1, task_.stack);
  return delivered_ < stack ? 0 : 1 + (delivered_ - stack);
}

bool TaskMachine::stacking() const {
  return task_.stack >= 2 && delivered_ >= 1 && delivered_ < task_.stack;
}

void TaskMachine::exploration_done(bool completed, const std::string& why) {
  if (state_ != MissionState::kExplore) return;
  explore_finished_ = true;
  explore_ok_ = completed;
  explore_why_ = why;
}

void TaskMachine::step_explore(const MachineInputs& in) {
  if (!explore_finished_) return;
  if (!explore_ok_) {
    fail(in, "exploration failed: " + explore_why_);
    return;
  }
  if (task_.kind == TaskKind::kExplore) {  // the exploration's end is home
    enter(MissionState::kDone, in, "explored and home: " + explore_why_);
    return;
  }
  if (KnownPallet* p = target(in.pose)) {
    enter(MissionState::kApproach, in,
          fmt::format("explored; {} pallets seen; pallet {} first", known_.size(), p->id));
  } else {
    fail(in, "explored, but no pallet seen");
  }
}

std::optional<int> TaskMachine::pallet_in_sweep(const Pose2& at) const {
  for (const auto& p : known_)
    if (footprint_distance(p, at) < sweep_reach()) return p.id;
  return std::nullopt;
}

std::optional<Pose2> TaskMachine::staging_pose(const KnownPallet& p, const Pose2& from) {
  // An opening face whose approach line (from the staging pose to the face, where the pick
  // routine drives without a planner) keeps the robot clear of walls and other pallets.
  const forklift::PalletGeometry geom;
  const OccupancyGrid g = painted_except(p.id);
  const planning::CostGrid c = planning::make_cost_grid(g, o_.planner.grid());
  const double need = o_.planner.robot_radius + o_.approach_margin_m;
  std::optional<Pose2> best;
  double best_d = 1e18;
  for (double face : {0.0, kPi}) {  // the opening faces: +x and -x
    const double n = p.pose.theta + face, d = geom.size_x / 2 + o_.staging_m + o_.body_radius;
    const double ux = std::cos(n), uy = std::sin(n);
    double clear = 1e9;
    for (double r = geom.size_x / 2 + o_.body_radius; r <= d + 1e-9; r += 0.02) {
      const int gx = g.cell_x(p.pose.x + r * ux), gy = g.cell_y(p.pose.y + r * uy);
      clear =
          g.in_bounds(gx, gy)
              ? std::min(clear,
                         static_cast<double>(c.distance[static_cast<size_t>(gy) * c.width + gx]))
              : 0.0;
    }
    if (clear < need) continue;
    const Pose2 s{p.pose.x + d * ux, p.pose.y + d * uy, wrap_angle(n + kPi)};
    const double dist = std::hypot(s.x - from.x, s.y - from.y);
    if (dist < best_d) best_d = dist, best = s;
  }
  return best;
}

void TaskMachine::step_approach(const MachineInputs& in, MachineOutput& out) {
  KnownPallet* p = target(in.pose);
  if (!p) {
    enter(MissionState::kSearch, in, "the pallet is no longer known");
    return;
  }
  // The staging pose and its approach line were chosen for the estimate the approach was
  // planned with: a pallet that moved or turned since (better seen from nearer) is approached
  // again, also when the robot has just arrived (the pick drives the line without a planner).
  const bool moved = distance(p->pose, approach_pallet_) > o_.pallet_moved_m ||
                     std::abs(angle_diff(p->pose.theta, approach_pallet_.theta)) >
                         o_.pallet_turned_deg * kPi / 180;
  if (goal_active_ && moved) {
    reset_goal();
    log_.push_back(
        fmt::format("{:.1f} s: approach: pallet {} now at ({:.2f}, {:.2f}, {:.0f} deg): "
                    "planned again",
                    in.t_s, p->id, p->pose.x, p->pose.y, p->pose.theta * 180 / kPi));
  }
  if (!goal_active_) {
    approach_pallet_ = p->pose;
    const auto s = staging_pose(*p, in.pose);
    if (!s) {
      fail(in, fmt::format("no room before pallet {}'s opening faces", p->id));
      return;
    }
    staging_ = *s;
  }
  switch (go_to(in, out, staging_, false, true)) {
    case Go::kReached:
      pick_ = std::make_unique<forklift::PickRoutine>(o_.pick, p->id);
      sightings_.clear();
      tare_n_.reset();
      enter(MissionState::kPick, in,
            fmt::format("pallet {}, attempt {}", p->id, pick_attempts_ + 1));
      break;
    case Go::kFailed:
      fail(in, fmt::format("cannot reach pallet {}: {}", p->id, last_reason_));
      break;
    case Go::kGoing:
      break;
  }
}

void TaskMachine::retry_pick(const MachineInputs& in, const std::string& why) {
  if (++pick_attempts_ >= o_.max_pick_attempts) {
    fail(in, fmt::format("pick failed {} times, last: {}", pick_attempts_, why));
    return;
  }
  backout_from_ = in.odom;
  after_backout_ = MissionState::kApproach;
  enter(MissionState::kBackOut, in, "pick failed (" + why + "): backing out to try again");
  fork_sent_ = false;
}

void TaskMachine::step_pick(const MachineInputs& in, MachineOutput& out) {
  // The load of the empty forks (their carriage, and the servos' offset) while they stand at the
  // insertion height: the lift is judged by what it adds to that.
  const auto before = pick_->state();
  if (!in.forks_moving &&
      (before == forklift::PickState::kAlign || before == forklift::PickState::kInsert))
    tare_n_ = in.fork_load_n;
  const auto o = pick_->step(in.t_s - state_t0_, in.odom, in.forks_moving, in.fork_height_mm);
  out.direct = true;
  out.v = o.v, out.w = o.w;
  out.fork_command = o.fork_command;
  const auto now = pick_->state();
  if (now != before && now != forklift::PickState::kDone && now != forklift::PickState::kFailed)
    log_.push_back(fmt::format("{:.1f} s: pick: {}", in.t_s, forklift::pick_state_name(now)));
  if (now == forklift::PickState::kFailed) {
    retry_pick(in, pick_->failure());
  } else if (now == forklift::PickState::kDone) {
    if (!tare_n_) {
      retry_pick(in, "the forks never stood still before the lift: its load cannot be judged");
      return;
    }
    const double lifted_n = in.fork_load_n - *tare_n_;
    if (lifted_n < o_.min_lift_n) {
      retry_pick(in, fmt::format("lifted {:.2f} N ({:.2f} N on the forks, {:.2f} N empty): no "
                                 "pallet on them",
                                 lifted_n, in.fork_load_n, *tare_n_));
      return;
    }
    // Where the pallet is on the forks: its last sightings before the forks went in, carried
    // by the map pose (the pick's own estimate is in odometry's frame, and odometry's scale
    // error over the approach and the insertion would be the offset's: 0.011 m at 3.6%), unless
    // the map pose jumped meanwhile (the two more than 0.05 m apart).
    if (const auto pp = pick_->pallet()) carry_offset_x_ = relative(in.odom, *pp).x;
    if (!sightings_.empty() && in.have_pose) {
      double x = 0;
      for (const auto& p : sightings_) x += relative(in.pose, p).x / sightings_.size();
      if (std::abs(x - carry_offset_x_) <= 0.05) carry_offset_x_ = x;
    }
    enter(MissionState::kCarry, in,
          fmt::format("pallet {} on the forks ({:.2f} N lifted, {:.3f} m ahead){}", target_id_,
                      lifted_n, carry_offset_x_, stacking() ? ", raised to stack" : ""));
    lifting_ = stacking();
    if (lifting_) out.fork_command = "stack";
  }
}

void TaskMachine::step_carry(const MachineInputs& in, MachineOutput& out) {
  if (lifting_) {  // to the stack height before driving
    out.direct = true;
    if (in.t_s - state_t0_ > 0.3 && !in.forks_moving) lifting_ = false;
    return;
  }
  const sim::Zone* zone = nullptr;
  for (const auto& z : zones_)
    if (z.name == task_.zone) zone = &z;
  if (!zone) {
    fail(in, "no drop zone '" + task_.zone + "'");
    return;
  }
  Go g;
  if (spot_index() < static_cast<int>(task_.spots.size())) {
    // onto the spot: a planned path to the start of a straight final leg along its heading
    const Pose2& spot = task_.spots[spot_index()];
    const double c = std::cos(spot.theta), s = std::sin(spot.theta);
    const double off = carry_offset_x_ + (stacking() ? o_.stack_short_m : 0.0);
    const Pose2 end{spot.x - off * c, spot.y - off * s, spot.theta};
    final_leg_ = end;
    g = go_to(in, out, {end.x - o_.place_leg_m * c, end.y - o_.place_leg_m * s, spot.theta}, true,
              true);
  } else {
    final_leg_.reset();
    g = go_to(in, out, {zone->cx, zone->cy, 0}, true, true, carry_offset_x_);
  }
  switch (g) {
    case Go::kReached:
      fork_sent_ = false;
      final_leg_.reset();
      place_end_ = reach_;
      creep_from_ = in.odom;
      creep_m_ = std::cos(reach_.theta) * (reach_.x - in.pose.x) +
                 std::sin(reach_.theta) * (reach_.y - in.pose.y);
      enter(MissionState::kPlace, in,
            fmt::format("at zone {}, spot {}", zone->name, spot_index() + 1));
      break;
    case Go::kFailed:
      final_leg_.reset();
      fail(in, "cannot carry the pallet to the zone: " + last_reason_);
      break;
    case Go::kGoing:
      break;
  }
}

void TaskMachine::step_place(const MachineInputs& in, MachineOutput& out) {
  out.direct = true;
  if (place_end_) {  // the path follower stopped within its tolerance: creep the rest, on odometry
    const double left = std::abs(creep_m_) - distance(in.odom, creep_from_);
    if (std::abs(creep_m_) > o_.place_align_m && left > 0 && in.t_s - state_t0_ < 5.0) {
      out.v = std::copysign(o_.place_align_v, creep_m_);
      return;
    }
    if (std::abs(creep_m_) > o_.place_align_m)
      log_.push_back(fmt::format("{:.1f} s: crept {:+.3f} m onto the place pose", in.t_s,
                                 std::copysign(distance(in.odom, creep_from_), creep_m_)));
    place_end_.reset();
    state_t0_ = in.t_s;
  }
  if (!fork_sent_) {
    if (stacking())
      out.fork_mm = o_.release_mm;  // just below the stack's top: the pallet stays on it
    else
      out.fork_command = "down";
    fork_sent_ = true;
    return;
  }
  if (in.t_s - state_t0_ < 0.5 || in.forks_moving) return;
  for (auto& p : known_) {
    if (p.id != target_id_) continue;
    p.delivered = true;
    p.pose = compose(in.pose, {carry_offset_x_, 0, 0});
  }
  ++delivered_;
  backout_from_ = in.odom;
  after_backout_ = task_.kind == TaskKind::kDeliver ? MissionState::kDone : MissionState::kHome;
  enter(MissionState::kBackOut, in, fmt::format("pallet {} put down", target_id_));
  pick_attempts_ = 0;
}

void TaskMachine::step_backout(const MachineInputs& in, MachineOutput& out) {
  out.direct = true;
  if (!fork_sent_ && after_backout_ == MissionState::kApproach) {
    out.fork_command = "down";
    fork_sent_ = true;
  }
  out.v = -o_.backout_v;
  if (distance(in.odom, backout_from_) >= o_.backout_m) {
    out.v = 0;
    if (after_backout_ != MissionState::kApproach) target_id_ = -1;
    if (after_backout_ == MissionState::kHome && delivered_ < expected_pallets()) {
      out.fork_command = "down";
      if (KnownPallet* p = target(in.pose)) {
        enter(MissionState::kApproach, in, fmt::format("backed out; pallet {} next", p->id));
      } else {  // one was not seen while exploring: look for it over the whole map
        viewpoint_ = -1, looking_ = false;
        enter(MissionState::kSearch, in,
              fmt::format("{} of {} pallets delivered, no other seen: searching", delivered_,
                          expected_pallets()));
      }
      return;
    }
    enter(after_backout_, in, "backed out");
  }
}

}  // namespace mbot::mission
