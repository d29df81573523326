// mission: one competition task (config/tasks/*.toml) over the stack's processes
// (mission/mission_node.hpp: the state machine, the path follower, tasks 3 and 4's exploration).
//   subscribes ODOMETRY (one step each), SLAM_POSE, SLAM_STATUS, SLAM_MAP (tasks 3, 4),
//              PALLET_DETECTIONS, FORKLIFT_STATUS, MISSION_COMMAND (pause, resume; a viewer);
//              MBOT_TIMESYNC (the host's clock: ODOMETRY stamped ahead of it is restamped);
//              in simulation TRUE_POSE, TRUE_PALLETS and SIM_COLLISION for the judge
//   publishes  MBOT_MOTOR_COMMAND (per ODOMETRY), FORKLIFT_COMMAND, SLAM_MODE (at the start:
//              localization on the given map, at the start pose or globally, or full SLAM for
//              tasks 3 and 4; again when localization is restarted), MISSION_STATUS (2 Hz and
//              on change)
//   writes     --out DIR (default out/mission): report.json (judged from the simulator's truth),
//              map.png, status.log, given_map.map (tasks 1 and 2: the map SLAM localizes in)
//   lockstep   with --lockstep NAME it acknowledges each ODOMETRY on SIM_ACK
//   settings   [task], [planner], [controller], [exploration], [mission] of --config profiles
// Exits 0 when the task succeeded (in simulation, judged; on a robot, the machine's done), 1 when
// it did not, 2 on errors (a bad task file). --check: the task file and its world loaded, and
// nothing else (no bus): 0 or 2.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>

#include "common/messages_lcm.hpp"
#include "common/process_lcm.hpp"
#include "forklift/pick.hpp"
#include "mission/mission_lcm.hpp"
#include "motion_controller/controller_settings.hpp"
#include "planning/mission.hpp"
#include "planning/planning_settings.hpp"
#include "slam/slam_lcm.hpp"

namespace {

using namespace mbot;
using namespace mbot::mission;

// The SLAM mode a task starts in: localization on the given map (at the known start, or
// globally), or full SLAM from the start (task 4).
slam::ModeRequest start_mode(const TaskSpec& task, const sim::World& world,
                             const std::string& map_file) {
  slam::ModeRequest r;
  if (explores(task)) {
    r.mode = slam::Mode::kFull;
    r.start = slam::SlamNode::Start::kAtPose;  // the start frame
    return r;
  }
  r.mode = slam::Mode::kLocalization;
  r.map_file = map_file;
  r.start = task.start_known ? slam::SlamNode::Start::kAtPose : slam::SlamNode::Start::kGlobal;
  r.pose = world.start;
  return r;
}

// Handles the bus until the task is done, failed or out of time (or the wall-time limit); the
// state said on every change and every 30 s. Returns the wall time taken.
double run_until_done(Bus& bus, const MissionNode& node, double wall_limit_min,
                      const std::atomic<bool>& stop) {
  const auto wall0 = std::chrono::steady_clock::now();
  auto wall_s = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  };
  const double limit = node.machine().task().time_limit_s;
  double last_report = 0;
  std::string last_state;
  while (!stop && !node.finished() && node.time_s() < limit) {
    bus.handle(20);
    // the pick's own steps too: a fault during a pick is then placed in the status log
    const auto pick = node.machine().pick_state();
    const std::string st = std::string(mission_state_name(node.machine().state())) +
                           (pick ? std::string("/") + forklift::pick_state_name(*pick) : "");
    if (st != last_state || node.time_s() - last_report >= 30) {
      const auto& log = node.machine().log();
      spdlog::info("mission: t={:.0f} s: {}{}", node.time_s(), st,
                   log.empty() ? "" : " (" + log.back() + ")");
      last_state = st, last_report = node.time_s();
    }
    if (wall_s() > wall_limit_min * 60) {
      spdlog::error("mission: wall-time limit (is the simulator running?)");
      break;
    }
  }
  return wall_s();
}

struct Args {
  std::string task_file, out_dir = "out/mission";
  uint64_t seed = 1;
  double wall_limit_min = 60;
  bool check = false;  // load the task file and its world, then exit
};

int write_outputs(const TaskSpec& task, const sim::World& world, const MissionNode& node,
                  const TruthRecord& truth, const planning::MissionOptions& mo, const Args& a,
                  double wall_s) {
  TaskReport r;
  r.task = task.name;
  r.task_number = static_cast<int>(task.kind);
  r.world = world.name;
  r.file = a.task_file;
  r.seed = a.seed;
  r.truth = truth.path();
  r.plans = node.plans();
  r.map = explores(task) ? sim::start_frame_map_in_world(world, node.slam_map()) : world.map;
  JudgeInputs in = truth.judge_inputs(node.time_s());
  in.success_radius = mo.success_radius;
  in.slam_map = &node.slam_map();
  in.coverage_robot_radius = mo.coverage_robot_radius, in.min_coverage = mo.min_coverage;
  judge_task(task, world, node.machine(), in, r);
  r.command_gaps = truth.stops().gaps();
  r.stop_latency_s = truth.stops().worst_s();
  if (!truth.simulated()) {  // a robot: no truth to judge by, the machine's word only
    r.success = node.machine().state() == MissionState::kDone;
    r.failure = node.machine().failure();
  }
  write_task_outputs(task, world, r, a.out_dir, fmt::format(" ({:.0f} s wall)", wall_s));
  return r.success ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  MissionNodeOptions o;
  planning::MissionOptions mo;
  Args a;
  auto options = [&](CLI::App& app, settings::Settings& s) {
    s.bind("task", task_machine_fields(o.machine));
    s.bind("planner", planning::planner_fields(o.machine.planner).only_flags({}));
    s.bind("controller", control::controller_fields(o.follower).only_flags({}));
    s.bind("exploration", planning::exploration_fields(o.exploration).only_flags({}));
    s.bind("mission", planning::mission_fields(mo));
    app.add_option("task", a.task_file, "task file (config/tasks/*.toml)")->required();
    app.add_option("--seed", a.seed, "the seed the simulator was given (the task's start)");
    app.add_option("--out", a.out_dir, "output directory");
    app.add_option("--wall-limit", a.wall_limit_min, "minutes of wall time before giving up")
        ->check(CLI::PositiveNumber);
    app.add_flag("--wait-for-start", o.wait_for_start,
                 "stand still until MISSION_COMMAND resume (a viewer's start button)");
    app.add_flag("--check", a.check,
                 "load the task file and its world (at --seed), say what they are and exit: 0 "
                 "when both are good, 2 with the error when not (./mbot mission checks first)");
  };
  return run_process(
      argc, argv, {"mission", "MBot competition task (mission state machine)"}, options,
      [&](const ProcessFlags& pf) {
        const ChannelNames name(
            pf.channel_overrides,
            {"FORKLIFT_COMMAND", "FORKLIFT_STATUS", "MBOT_MOTOR_COMMAND", "MBOT_TIMESYNC",
             "MBOT_WHEEL_PWM", "MISSION_COMMAND", "MISSION_STATUS", "ODOMETRY", "PALLET_DETECTIONS",
             "SIM_ACK", "SIM_COLLISION", "SLAM_MAP", "SLAM_MODE", "SLAM_POSE", "SLAM_STATUS",
             "TRUE_PALLETS", "TRUE_POSE"});
        const TaskSpec task = load_task(a.task_file);
        const sim::World world = load_task_world(task, a.seed);
        if (a.check) {
          spdlog::info("mission: {}: task {} ({}) '{}' on '{}', seed {}: good", a.task_file,
                       static_cast<int>(task.kind), task_kind_name(task.kind), task.name,
                       world.name, a.seed);
          return 0;
        }
        std::filesystem::create_directories(a.out_dir);
        std::optional<OccupancyGrid> given;
        const std::string map_file = a.out_dir + "/given_map.map";
        if (!explores(task)) {
          given = given_map(world);
          write_course_map(*given, map_file);
        }
        MissionNode node(task_in_frame(task, world), zones_in_frame(task, world),
                         explores(task) ? Pose2{} : world.start, o, given);
        Bus bus(pf.url);
        const auto& stop_requested = install_stop_signals();
        TruthRecord truth(world);
        truth.subscribe(bus, name("TRUE_POSE"), name("TRUE_PALLETS"), name("SIM_COLLISION"),
                        {name("MBOT_MOTOR_COMMAND"), name("MBOT_WHEEL_PWM")});
        MissionLink link(bus, name, task, node, truth, start_mode(task, world, map_file),
                         pf.lockstep);
        spdlog::info("mission: task {} ({}) '{}' on '{}', seed {}; output in {}",
                     static_cast<int>(task.kind), task_kind_name(task.kind), task.name, world.name,
                     a.seed, a.out_dir);
        if (o.wait_for_start) spdlog::info("mission: waiting for MISSION_COMMAND resume");
        const double wall_s = run_until_done(bus, node, a.wall_limit_min, stop_requested);
        link.stop();
        return write_outputs(task, world, node, truth, mo, a, wall_s);
      });
}
