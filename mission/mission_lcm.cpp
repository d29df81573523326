// The mission process's messages (mission_lcm.hpp).
#include "mission/mission_lcm.hpp"

#include <fmt/format.h>

#include <mbot_lcm_msgs/mbot_motor_command_t.hpp>
#include <mbot_lcm_msgs/mission_command_t.hpp>
#include <mbot_lcm_msgs/occupancy_grid_t.hpp>
#include <mbot_lcm_msgs/odometry_t.hpp>
#include <mbot_lcm_msgs/pose_xyt_t.hpp>
#include <mbot_lcm_msgs/sim_collision_t.hpp>

#include "common/messages_lcm.hpp"
#include "common/occupancy_grid_lcm.hpp"
#include "forklift/forklift_lcm.hpp"

namespace mbot::mission {

mbot_lcm_msgs::mission_status_t to_lcm(const MissionNode& n, const TaskSpec& task, int64_t utime) {
  const TaskMachine& m = n.machine();
  mbot_lcm_msgs::mission_status_t s{};
  s.utime = utime;
  s.task = task.name;
  s.task_kind = static_cast<int8_t>(task.kind);
  s.state = mission_state_name(m.state());
  if (const auto ps = m.pick_state()) s.pick_state = forklift::pick_state_name(*ps);
  if (!m.log().empty()) s.message = m.log().back();
  s.failure = m.failure();
  s.waypoints_reached = m.waypoints_reached();
  s.delivered = m.delivered();
  for (const auto& k : m.pallets()) {
    mbot_lcm_msgs::mission_pallet_t p{};
    p.id = k.id;
    p.x = static_cast<float>(k.pose.x);
    p.y = static_cast<float>(k.pose.y);
    p.theta = static_cast<float>(k.pose.theta);
    p.seen = k.seen;
    p.delivered = k.delivered;
    s.pallets.push_back(p);
  }
  s.num_pallets = static_cast<int32_t>(s.pallets.size());
  for (const auto& q : n.plan())
    s.plan.push_back(mbot::to_lcm<mbot_lcm_msgs::pose_xyt_t>({utime, q}));
  s.num_plan = static_cast<int32_t>(s.plan.size());
  s.paused = n.paused();
  for (const auto& z : m.zones()) {
    mbot_lcm_msgs::mission_zone_t q{};
    q.name = z.name;
    q.cx = static_cast<float>(z.cx), q.cy = static_cast<float>(z.cy);
    q.width = static_cast<float>(z.w), q.height = static_cast<float>(z.h);
    s.zones.push_back(q);
  }
  s.num_zones = static_cast<int32_t>(s.zones.size());
  return s;
}

TruthRecord::TruthRecord(const sim::World& world) {
  for (const auto& p : world.pallets) {
    sim::PalletState s;
    s.spec = p;
    pallets_.push_back(s);
  }
}

void TruthRecord::subscribe(Bus& bus, const std::string& pose, const std::string& pallets,
                            const std::string& collision,
                            const std::vector<std::string>& commands) {
  bus.subscribe<mbot_lcm_msgs::pose_xyt_t>(pose, [this](const auto& m) {
    const auto p = mbot::from_lcm(m);
    robot_ = p.pose;
    have_pose_ = true;
    stops_.on_truth(p.utime, robot_);
    path_.add(robot_);
  });
  for (const auto& c : commands)
    bus.subscribe_raw(c, [this](const std::string& ch, const uint8_t*, size_t) {
      stops_.on_command(ch);
    });
  bus.subscribe<mbot_lcm_msgs::pallets_t>(pallets, [this](const auto& m) { on_pallets(m); });
  bus.subscribe<mbot_lcm_msgs::sim_collision_t>(collision, [this](const auto& m) {
    if (m.total_collisions <= collisions_) return;
    collisions_ = m.total_collisions;
    events_.push_back(fmt::format("{:.1f} s: WALL CONTACT at ({:.2f}, {:.2f}) while {}",
                                  m.utime * 1e-6, m.x, m.y, doing_));
  });
}

void TruthRecord::on_pallets(const mbot_lcm_msgs::pallets_t& m) {
  if (m.num < 0 || static_cast<size_t>(m.num) != m.pallets.size())
    throw MessageError("TRUE_PALLETS: num does not match the pallets");
  if (m.pushes > pushes_)
    events_.push_back(fmt::format("{:.1f} s: A PALLET PUSHED ({} so far) while {}", m.utime * 1e-6,
                                  m.pushes, doing_));
  pushes_ = m.pushes;
  drops_ = m.drops;
  for (const auto& q : m.pallets) {
    auto it = std::find_if(pallets_.begin(), pallets_.end(),
                           [&](const sim::PalletState& p) { return p.spec.id == q.id; });
    if (it == pallets_.end()) continue;  // not in the task's world: not judged
    if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.theta))
      throw MessageError("TRUE_PALLETS: a non-finite pose");
    it->spec.pose = {q.x, q.y, q.theta};
    it->z = q.z;
    it->place = static_cast<sim::PalletPlace>(std::clamp<int>(q.place, 0, 3));
    it->on = q.on;
  }
}

JudgeInputs TruthRecord::judge_inputs(double time_s) const {
  JudgeInputs in;
  in.time_s = time_s;
  in.collisions = collisions_;
  in.pushes = pushes_;
  in.drops = drops_;
  in.robot = robot_;
  in.pallets = pallets_;
  in.waypoint_err_m = wp_err_;
  in.events = events_;
  return in;
}

MissionLink::MissionLink(Bus& bus, const ChannelNames& name, const TaskSpec& task,
                         MissionNode& node, TruthRecord& truth, const slam::ModeRequest& start,
                         const std::string& lockstep)
    : bus_(bus),
      name_(name),
      task_(task),
      node_(node),
      truth_(truth),
      start_(start),
      ask_(start.mode, start.start == slam::SlamNode::Start::kGlobal),
      odometry_clock_(bus, name("MBOT_TIMESYNC"), !lockstep.empty(), "mission"),
      lockstep_(lockstep) {
  bus.subscribe<mbot_lcm_msgs::pose_xyt_t>(
      name("SLAM_POSE"), [this](const auto& m) { node_.on_slam_pose(mbot::from_lcm(m)); });
  bus.subscribe<mbot_lcm_msgs::slam_status_t>(name("SLAM_STATUS"), [this](const auto& m) {
    const slam::SlamStatus s = slam::from_lcm(m);
    ask_.on_status(s.mode, s.global);
    node_.on_slam_health(
        {s.utime, s.mode == slam::Mode::kLocalization, s.scans, s.spread_m, s.fit});
  });
  bus.subscribe<mbot_lcm_msgs::occupancy_grid_t>(
      name("SLAM_MAP"), [this](const auto& m) { node_.on_map(grid_from_lcm(m)); });
  bus.subscribe<mbot_lcm_msgs::pallet_detections_t>(
      name("PALLET_DETECTIONS"),
      [this](const auto& m) { node_.on_frame(forklift::from_lcm(m), m.utime); });
  bus.subscribe<mbot_lcm_msgs::forklift_status_t>(
      name("FORKLIFT_STATUS"), [this](const auto& m) { node_.on_forks(forklift::from_lcm(m)); });
  bus.subscribe<mbot_lcm_msgs::odometry_t>(
      name("ODOMETRY"), [this](const auto& m) { on_odometry(mbot::from_lcm(m)); });
  bus.subscribe<mbot_lcm_msgs::mission_command_t>(name("MISSION_COMMAND"), [this](const auto& m) {
    if (m.command != "pause" && m.command != "resume") {
      spdlog::warn("mission: MISSION_COMMAND '{}' ignored (pause, resume)", m.command);
      return;
    }
    if ((m.command == "pause") != node_.paused())
      spdlog::info("mission: {} (MISSION_COMMAND)", m.command == "pause" ? "paused" : "resumed");
    node_.set_paused(m.command == "pause");
  });
}

void MissionLink::motor(const control::Command& c, int64_t utime) {
  mbot_lcm_msgs::mbot_motor_command_t m{};
  m.utime = utime, m.trans_v = static_cast<float>(c.v);
  m.angular_v = static_cast<float>(c.w);
  bus_.publish(name_("MBOT_MOTOR_COMMAND"), m);
}

void MissionLink::on_odometry(const TimedPose& board) {
  const TimedPose p{odometry_clock_.to_host(board.utime), board.pose};
  if (ask_.due(p.utime)) {  // SLAM in the task's mode, at the first tick (again if lost)
    slam::ModeRequest r = start_;
    if (ask_.losses() > 0 && r.start == slam::SlamNode::Start::kAtPose && node_.map_pose())
      r.pose = *node_.map_pose();  // SLAM restarted: from where the robot is now, not the start
    if (ask_.resends())
      spdlog::warn("mission: SLAM is not in the task's mode yet; SLAM_MODE sent again ({} of {})",
                   ask_.resends(), ask_.max_resends());
    else if (ask_.losses() > 0)
      spdlog::warn("mission: SLAM left the task's mode (restarted without its checkpoint?): {}",
                   slam::describe(r));
    bus_.publish(name_("SLAM_MODE"), slam::to_lcm(r, p.utime));
  }
  const int restarts = node_.odometry_restarts();
  const MissionCommands c = node_.on_odometry(p.utime, p.pose);
  if (node_.odometry_restarts() > restarts)
    spdlog::info(
        "mission: odometry started again at t={:.2f} s (restarted firmware, a reset board): "
        "continued from the last pose",
        p.utime * 1e-6);
  motor(node_.finished() ? control::Command{} : c.motor, p.utime);
  if (c.forks) bus_.publish(name_("FORKLIFT_COMMAND"), forklift::to_lcm(*c.forks, p.utime));
  if (c.restart_localization) {
    const slam::ModeRequest r{slam::Mode::kLocalization, "", slam::SlamNode::Start::kGlobal, {}};
    bus_.publish(name_("SLAM_MODE"), slam::to_lcm(r, p.utime));
  }
  if (c.status) bus_.publish(name_("MISSION_STATUS"), to_lcm(node_, task_, p.utime));
  while (node_.machine().waypoints_reached() > reached_)
    truth_.waypoint_reached(task_.waypoints[reached_++]);
  truth_.note_state(mission_state_name(node_.machine().state()));
  publish_ack(bus_, name_("SIM_ACK"), board.utime, lockstep_);  // the tick as it came
}

void MissionLink::stop() {
  const auto utime = static_cast<int64_t>(node_.time_s() * 1e6);
  motor({}, utime);
  bus_.publish(name_("MISSION_STATUS"), to_lcm(node_, task_, utime));
}

}  // namespace mbot::mission
