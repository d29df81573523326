// One competition task in-process on the simulated robot (task_run.hpp).
#include "evals/task_run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "common/plot.hpp"
#include "evals/eval_common.hpp"
#include "evals/sim_robot.hpp"
#include "forklift/bus.hpp"
#include "motion_controller/path_follower.hpp"
#include "sim/warehouse.hpp"

namespace mbot::evals {

using mission::explores;
using mission::given_map;
using mission::task_in_frame;
using mission::zones_in_frame;

namespace {

// Tasks 1, 2 and 4: the machine over localization on the given map (or full SLAM and the
// exploration), the camera and the forks.
class Runner {
 public:
  Runner(const mission::TaskSpec& task, const sim::World& world, uint64_t seed,
         const TaskRunSettings& s)
      : task_(task),
        world_(world),
        s_(s),
        robot_(world, robot_config(task, world, seed, s)),
        wh_(world, {}),
        wire_(wh_.servo_bus()),
        bus_(wire_, forklift::BusOptions{}),
        lift_(bus_, s.forks),
        cam_(world.map, s.camera),
        det_(s.detector, forklift::default_pallet_table(static_cast<int>(world.pallets.size())),
             s.camera.model, cam_.intrinsics()),
        machine_(task_in_frame(task, world), s.machine, explores(task) ? Pose2{} : world.start,
                 zones_in_frame(task, world)),
        explore_(explore_options(task, s)),
        follower_(follower_options(s)),
        rng_(seed * 7919 + 3) {
    if (explores(task)) return;
    const OccupancyGrid map = given_map(world);
    robot_.slam_mut().set_map(map);
    machine_.set_map(map);
  }
  TaskReport run();

 private:
  static SimRobotConfig robot_config(const mission::TaskSpec& task, const sim::World& w,
                                     uint64_t seed, const TaskRunSettings& s) {
    SimRobotConfig rc;
    rc.sim = s.explore.sim;
    rc.fw = sim_firmware_config();
    rc.ctrl = follower_options(s);
    rc.seed = seed;
    slam::SlamOptions so = s.explore.slam;
    if (explores(task)) {  // full SLAM from an empty map, sized as eval explore does
      so.map_size_x = so.map_size_y = 2 * std::max(w.map.size_x(), w.map.size_y()) + 2;
      so.map_origin_x = so.map_origin_y = -so.map_size_x / 2;
      rc.slam = so;
      return rc;
    }
    so.mode = slam::Mode::kLocalization;
    so.freeze_after_scans = 0;
    so.home_relocalize_radius = 0;
    so.fit_map_to(w.map);
    so.initial_pose = w.start;
    so.global_localization = !task.start_known;
    rc.slam = so;
    return rc;
  }
  static planning::ExplorationOptions explore_options(const mission::TaskSpec& task,
                                                      const TaskRunSettings& s) {
    planning::ExplorationOptions o = s.explore.exploration;
    o.max_time_s = task.time_limit_s;
    return o;
  }
  static control::FollowerOptions follower_options(const TaskRunSettings& s) {
    control::FollowerOptions f = s.explore.ctrl;
    f.final_heading = true;
    return f;
  }
  void tick();
  void explore_step(const mission::MachineInputs& in);
  void frame();
  std::string known_as(int id, const Pose2& pallet, const Pose2& truth) const;
  void judge(TaskReport& r) const;

  const mission::TaskSpec& task_;
  const sim::World& world_;
  const TaskRunSettings& s_;
  SimRobot robot_;
  sim::Warehouse wh_;
  forklift::LoopbackTransport wire_;
  forklift::DynamixelBus bus_;
  forklift::Forklift lift_;
  sim::CameraRenderer cam_;
  forklift::PalletDetector det_;
  mission::TaskMachine machine_;
  planning::Exploration explore_;
  double next_explore_ = 1.0, next_map_ = 0.0;
  control::PathFollower follower_;
  std::mt19937_64 rng_;
  double spread_ = 0.0;  ///< the filter's core spread after the last processed scan
  double fit_ = 1.0;     ///< the last processed scan's match inlier fraction
  int64_t next_frame_ = 0, next_fork_ = 0;
  Pose2 prev_truth_;
  std::vector<Pose2> truth_;
  std::vector<std::vector<Pose2>> plans_;
  std::vector<double> wp_err_;
  int contacts_ = 0, pushes_ = 0, lifts_ = 0, carried_ = 0;
  void forks_events(const Pose2& truth);
  /// What the mission is doing, for the contact and push events.
  std::string doing() const {
    return std::string(mission::mission_state_name(machine_.state())) +
           (machine_.pick_state()
                ? std::string(" / ") + forklift::pick_state_name(*machine_.pick_state())
                : "");
  }
  std::vector<std::string> events_;  ///< what the judge saw (wall contacts, pallets pushed)
};

void Runner::frame() {
  const Pose2 truth = robot_.sim().true_pose();
  const auto img = cam_.render(prev_truth_, truth, wh_.pallets(), rng_);
  const auto& m = s_.camera.model;
  const auto fr = det_.process(img.data(), m.width, m.height, m.width);
  const auto& op = robot_.firmware().odometry().pose();
  Pose2 pose;
  const bool have = robot_.pose(pose) && robot_.slam().scans_processed() > 0;
  machine_.observe(fr, {op.x, op.y, op.theta}, have ? std::optional<Pose2>(pose) : std::nullopt,
                   robot_.now_us());
}

void Runner::explore_step(const mission::MachineInputs& in) {
  if (!in.have_pose || in.t_s < next_explore_) return;
  next_explore_ = in.t_s + s_.explore.exploration.update_period_s;
  const auto eo = explore_.update(machine_.explore_map(in.pose), in.pose, in.t_s);
  if (eo.new_path) {
    follower_.set_path(eo.path);
    plans_.push_back(eo.path);
  }
  if (eo.state == planning::ExploreState::kCompleted)
    machine_.exploration_done(true, eo.message);
  else if (eo.state == planning::ExploreState::kFailed)
    machine_.exploration_done(false, eo.message);
}

void Runner::tick() {
  robot_.sense();
  mission::MachineInputs in;
  in.t_s = robot_.time_s();
  const auto& op = robot_.firmware().odometry().pose();
  in.odom = {op.x, op.y, op.theta};
  // the pose is the map's once localization has processed a scan (before: odometry's frame)
  in.have_pose = robot_.pose(in.pose) && robot_.slam().scans_processed() > 0;
  in.spread_m = spread_;
  in.fit = fit_;
  in.path_done = follower_.done();
  const auto& fs = lift_.status();
  in.forks_moving = fs.moving;
  in.fork_height_mm = fs.height_mm;
  in.fork_load_n = fs.lifted_n;
  if (explores(task_) && in.t_s >= next_map_) {  // the planner's map: SLAM's, once a second
    machine_.set_map(robot_.slam().map());
    next_map_ = in.t_s + 1.0;
  }
  if (machine_.state() == mission::MissionState::kExplore) explore_step(in);
  const auto out = machine_.step(in);
  if (out.new_path) {
    follower_.set_path(out.path);
    plans_.push_back(out.path);
  }
  if (out.fork_command) lift_.command({*out.fork_command, 0, 0});
  if (out.fork_mm) lift_.command({"", *out.fork_mm, 0});
  if (out.restart_localization) robot_.slam_mut().restart_global();
  control::Command c;
  if (out.direct)
    c = {out.v, out.w};
  else if (in.have_pose)
    c = robot_.guarded(follower_.update(in.pose));
  if (const auto u = robot_.act(c); u && u->processed) {
    spread_ = robot_.slam().filter().core_spread(u->pose);
    fit_ = u->fit;
  }
  const Pose2 truth = robot_.sim().true_pose();
  if (!world_.pallets.empty())
    for (int k = 0; k < 10; ++k)
      wh_.step(0.001, interpolate(prev_truth_, 0, truth, 10, k + 1), s_.explore.sim.body_radius);
  if (robot_.now_us() >= next_fork_) {
    lift_.update(0.02);
    next_fork_ += 20'000;
  }
  if (robot_.now_us() >= next_frame_) {
    next_frame_ += static_cast<int64_t>(1e6 / s_.camera.model.rate_hz);
    if (machine_.wants_frames() && !world_.pallets.empty()) frame();
  }
  if (robot_.sim().collisions() > contacts_) {
    contacts_ = robot_.sim().collisions();
    events_.push_back(fmt::format(
        "{:.1f} s: WALL CONTACT at ({:.2f}, {:.2f}, {:.0f} deg) while {}", robot_.time_s(),
        truth.x, truth.y, truth.theta * 180 / kPi, doing()));
  }
  if (wh_.pushes() > pushes_) {
    pushes_ = wh_.pushes();
    const auto& p = wh_.pallets()[static_cast<size_t>(wh_.last_pushed())].spec;
    events_.push_back(fmt::format(
        "{:.1f} s: PALLET {} PUSHED by the {} (now at ({:.3f}, {:.3f})), the robot at ({:.2f}, "
        "{:.2f}, {:.0f} deg) while {}{}",
        robot_.time_s(), p.id, wh_.last_push_by_body() ? "body" : "forks", p.pose.x, p.pose.y,
        truth.x, truth.y, truth.theta * 180 / kPi, doing(), known_as(p.id, p.pose, truth)));
  }
  forks_events(truth);
  prev_truth_ = truth;
  if (truth_.empty() || distance(truth_.back(), truth) > 0.02) truth_.push_back(truth);
}

// Where the mission has a pallet and the robot (in the world), against the truth.
std::string Runner::known_as(int id, const Pose2& pallet, const Pose2& truth) const {
  const auto& known = machine_.pallets();
  const auto k = std::find_if(known.begin(), known.end(), [&](const auto& q) { return q.id == id; });
  if (k == known.end()) return "; the mission had not seen it";
  const Pose2 at = explores(task_) ? compose(world_.start, k->pose) : k->pose;
  std::string out = fmt::format("; the mission had it at ({:.3f}, {:.3f}), {:.3f} m off", at.x,
                                at.y, std::hypot(at.x - pallet.x, at.y - pallet.y));
  Pose2 pose;
  if (robot_.pose(pose)) {
    const Pose2 est = explores(task_) ? compose(world_.start, pose) : pose;
    out += fmt::format(", the robot {:.3f} m off", std::hypot(est.x - truth.x, est.y - truth.y));
  }
  return out;
}

// At each lift and put-down: where the pallet truly is on the forks and how far the pose the
// mission steers by is off, both in the robot's frame (what a placement error is made of).
void Runner::forks_events(const Pose2& truth) {
  int carried = 0;
  const sim::PalletState* on = nullptr;
  for (const auto& p : wh_.pallets())
    if (p.place == sim::PalletPlace::kCarried) ++carried, on = &p;
  if (wh_.lifts() == lifts_ && carried == carried_) return;
  Pose2 pose;
  std::string pose_err = "no pose";
  if (robot_.pose(pose)) {
    const Pose2 est = explores(task_) ? compose(world_.start, pose) : pose;
    const Pose2 e = relative(truth, est);
    pose_err = fmt::format("pose off by {:+.3f} m ahead, {:+.3f} m left, {:+.1f} deg", e.x, e.y,
                           e.theta * 180 / kPi);
  }
  if (wh_.lifts() > lifts_ && on)
    events_.push_back(
        fmt::format("{:.1f} s: pallet {} lifted {:.3f} m ahead, {:+.3f} m left (truth); {}",
                    robot_.time_s(), on->spec.id, on->in_robot.x, on->in_robot.y, pose_err));
  else if (carried < carried_)
    events_.push_back(fmt::format("{:.1f} s: pallet put down; {}", robot_.time_s(), pose_err));
  lifts_ = wh_.lifts(), carried_ = carried;
}

TaskReport Runner::run() {
  TaskReport r;
  if (!lift_.start()) {
    r.failure = "forklift: " + lift_.status().error;
    return r;
  }
  prev_truth_ = robot_.sim().true_pose();
  next_frame_ = next_fork_ = robot_.now_us();
  int reached = 0;
  while (robot_.time_s() < task_.time_limit_s) {
    tick();
    if (machine_.waypoints_reached() > reached) {
      const Pose2& w = task_.waypoints[reached++];
      const Pose2 t = robot_.sim().true_pose();
      wp_err_.push_back(std::hypot(t.x - w.x, t.y - w.y));
    }
    const auto st = machine_.state();
    if (st == mission::MissionState::kDone || st == mission::MissionState::kFailed) break;
  }
  judge(r);
  return r;
}

void Runner::judge(TaskReport& r) const {
  r.truth = truth_;
  r.plans = plans_;
  r.map = explores(task_) ? sim::start_frame_map_in_world(world_, robot_.slam().map()) : world_.map;
  mission::JudgeInputs in;
  in.time_s = robot_.time_s();
  in.collisions = robot_.sim().collisions();
  in.pushes = wh_.pushes();
  in.drops = wh_.drops();
  in.robot = robot_.sim().true_pose();
  in.pallets = wh_.pallets();
  in.waypoint_err_m = wp_err_;
  in.events = events_;
  in.success_radius = s_.explore.mission.success_radius;
  mission::judge_task(task_, world_, machine_, in, r);
}

TaskReport run_explore_task(const mission::TaskSpec& task, const sim::World& world, uint64_t seed,
                            const TaskRunSettings& s) {
  ExploreSettings es = s.explore;
  es.exploration.max_time_s = task.time_limit_s;
  const ExploreRun e = run_exploration(world, seed, es);
  TaskReport r;
  r.time_s = e.time_s;
  r.collisions = e.collisions;
  r.home_err_m = e.home_err_m;
  r.coverage = e.coverage;
  r.final_state = e.state;
  r.log = e.log;
  r.unexplored = e.unexplored;
  r.truth = e.truth;
  r.map = sim::start_frame_map_in_world(world, e.map);
  const double need = es.mission.min_coverage;
  r.success = e.success && e.coverage >= need;
  if (!r.success)
    r.failure = !e.success ? fmt::format("{}: {}", e.state, e.message)
                           : fmt::format("coverage {:.1f}% < {:.0f}%", 100 * e.coverage,
                                         100 * need);
  return r;
}

}  // namespace

TaskReport run_task(const mission::TaskSpec& task, uint64_t seed, const TaskRunSettings& s) {
  const sim::World world = load_task_world(task, seed);
  TaskReport r;
  if (task.kind == mission::TaskKind::kExplore) {
    r = run_explore_task(task, world, seed, s);
  } else {
    Runner runner(task, world, seed, s);
    r = runner.run();
  }
  r.task = task.name;
  r.task_number = static_cast<int>(task.kind);
  r.world = world.name;
  r.seed = seed;
  return r;
}

}  // namespace mbot::evals
