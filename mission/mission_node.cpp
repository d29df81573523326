// The mission process's logic (mission_node.hpp).
#include "mission/mission_node.hpp"

#include <algorithm>

namespace mbot::mission {

namespace {

control::FollowerOptions with_heading(control::FollowerOptions f) {
  f.final_heading = true;  // a task's goals are poses: a waypoint's, a pallet face's, a spot's
  return f;
}

void keep_recent(std::vector<TimedPose>& h, const TimedPose& p) {
  h.push_back(p);
  if (h.size() > 4000) h.erase(h.begin(), h.begin() + 2000);  // 20 s at 100 Hz is plenty
}

}  // namespace

MissionNode::MissionNode(const TaskSpec& task, std::vector<sim::Zone> zones, const Pose2& home,
                         const MissionNodeOptions& o, std::optional<OccupancyGrid> given)
    : task_(task),
      o_(o),
      machine_(task, o.machine, home, std::move(zones)),
      explore_([&] {
        planning::ExplorationOptions e = o.exploration;
        e.max_time_s = task.time_limit_s;
        return e;
      }()),
      follower_(with_heading(o.follower)),
      source_(o.follower.stale_timeout_s, o.follower.stale_timeout_s),
      explores_(!given),
      paused_(o.wait_for_start) {
  if (given) machine_.set_map(*given);
}

void MissionNode::on_slam_pose(const TimedPose& p) {
  if (!health_) {  // before SLAM runs in the mission's mode: kept until its status says so
    held_pose_ = p;
    return;
  }
  source_.on_slam(p.pose, p.utime);
  slam_seen_ = true;
}

void MissionNode::on_slam_health(const SlamHealth& h) {
  // Until SLAM runs in the mission's mode (localization on the given map, or full SLAM for task
  // 4) its poses are in another frame. A scan's pose comes just before its status.
  if (h.localizing == explores_) return;
  const bool first = !health_;
  health_ = h;
  if (first && held_pose_ && held_pose_->utime == h.utime) on_slam_pose(*held_pose_);
}

void MissionNode::on_map(OccupancyGrid map) {
  if (explores_) new_map_ = std::move(map);
}

void MissionNode::on_frame(forklift::FrameResult frame, int64_t utime) {
  frames_.emplace_back(utime, std::move(frame));
  while (frames_.size() > 50) frames_.pop_front();
}

void MissionNode::apply_frames() {
  // a frame taken up to the previous ODOMETRY: in lockstep it has arrived by now, whatever the
  // order in which the detector's and the firmware's messages came
  while (!frames_.empty() && frames_.front().first <= prev_odom_) {
    const auto& [utime, frame] = frames_.front();
    Pose2 odom, pose;
    if (machine_.wants_frames() && pose_at(odom_hist_, utime, odom, 200'000)) {
      const bool localized = health_ && pose_at(map_hist_, utime, pose, 200'000);
      machine_.observe(frame, odom, localized ? std::optional<Pose2>(pose) : std::nullopt, utime);
    }
    frames_.pop_front();
  }
}

void MissionNode::new_plan(const std::vector<Pose2>& path) {
  follower_.set_path(path);
  if (plans_.size() >= kKeptPlans) plans_.erase(plans_.begin());
  plans_.push_back(path);
  plan_ = path;
  planned_ = true;
}

void MissionNode::explore_step(const MachineInputs& in) {
  if (!in.have_pose || in.t_s < next_explore_) return;
  next_explore_ = in.t_s + o_.exploration.update_period_s;
  const auto eo = explore_.update(machine_.explore_map(in.pose), in.pose, in.t_s);
  if (eo.new_path) new_plan(eo.path);
  if (!eo.message.empty()) machine_.note(in.t_s, "exploration: " + eo.message);
  if (eo.state == planning::ExploreState::kCompleted)
    machine_.exploration_done(true, eo.message);
  else if (eo.state == planning::ExploreState::kFailed)
    machine_.exploration_done(false, eo.message);
}

void MissionNode::set_paused(bool paused) {
  if (paused != paused_) status_now_ = true;
  paused_ = paused;
}

MissionCommands MissionNode::on_odometry(int64_t utime, const Pose2& board_odom) {
  MissionCommands c;
  // The same ODOMETRY again (the simulator resends a tick while a participant is slow to
  // acknowledge it; a duplicated message): one step per stamp, the repeat gets its motor command.
  if (utime == last_step_utime_) {
    c.motor = last_motor_;
    return c;
  }
  last_step_utime_ = utime;
  const Pose2 odom = odometry_.on_odometry(utime, board_odom);
  now_ = utime;
  if (paused_) {  // standing still; poses and maps are kept, camera frames dropped
    source_.on_odometry(odom, utime);
    frames_.clear();
    c.status = status_now_ || now_ - last_status_ >= static_cast<int64_t>(o_.status_period_s * 1e6);
    if (c.status) last_status_ = now_, status_now_ = false;
    last_motor_ = c.motor;
    return c;
  }
  source_.on_odometry(odom, utime);
  keep_recent(odom_hist_, {utime, odom});
  MachineInputs in;
  in.t_s = time_s();
  in.odom = odom;
  // a pose only from SLAM in the mission's mode (before its first, odometry is in another frame)
  in.have_pose = slam_seen_ && health_->scans > 0 && source_.pose(utime, in.pose);
  if (in.have_pose) keep_recent(map_hist_, {utime, in.pose});
  apply_frames();
  prev_odom_ = utime;
  if (health_) in.spread_m = health_->spread_m, in.fit = health_->fit;
  in.path_done = follower_.done();
  in.forks_moving = forks_.moving;
  in.fork_height_mm = forks_.height_mm;
  in.fork_load_n = forks_.lifted_n;
  if (new_map_) {  // the planner's map: SLAM's, as it comes (about 1 Hz)
    slam_map_ = std::move(*new_map_);
    new_map_.reset();
    machine_.set_map(slam_map_);
  }
  planned_ = false;
  if (explores_ && machine_.state() == MissionState::kExplore) explore_step(in);
  const MachineOutput out = machine_.step(in);
  if (out.new_path) new_plan(out.path);
  if (out.fork_command) c.forks = forklift::ForkliftCommand{*out.fork_command, 0, 0};
  if (out.fork_mm) c.forks = forklift::ForkliftCommand{"", *out.fork_mm, 0};
  c.restart_localization = out.restart_localization;
  if (out.direct)
    c.motor = {out.v, out.w};
  else if (in.have_pose)
    c.motor = follower_.update(in.pose);
  c.new_plan = planned_;
  const bool changed = machine_.state() != last_state_;
  last_state_ = machine_.state();
  if (changed || c.new_plan || status_now_ || utime - last_status_ >= o_.status_period_s * 1e6) {
    c.status = true;
    last_status_ = utime, status_now_ = false;
  }
  last_motor_ = c.motor;
  return c;
}

bool MissionNode::finished() const {
  return machine_.state() == MissionState::kDone || machine_.state() == MissionState::kFailed;
}

}  // namespace mbot::mission
