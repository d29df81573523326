// eval tasks: every shipped task file (config/tasks/*.toml) on its world, seeds varying the
// sensor noise, the start pose and the pallet placement; and `mission TASK_FILE`, one task run
// with its report (out/mission/: report.json, map.png, status.log).
// Targets (issue 12): task 1 100% of 10 seeds on each world; task 2 100% of 10; task 3 >= 95% of
// 20 on each of 3 worlds; task 4 >= 90% of 10 on each warehouse world, mean time <= 8 min;
// pallet placement <= 0.05 m mean, <= 0.15 m worst.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>

#include "evals/eval_common.hpp"
#include "evals/task_run.hpp"
#include "motion_controller/controller_settings.hpp"
#include "planning/planning_settings.hpp"
#include "sim/sim_settings.hpp"
#include "slam/slam_settings.hpp"

namespace mbot::evals {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

struct TasksArgs {
  std::vector<std::string> files;
  std::string json_path, png_dir = "out/eval", out_dir = "out/mission";
  int task = 0, seeds = 10, first_seed = 1, jobs = 1;
  uint64_t seed = 1;
  TaskRunSettings run;
  EvalSettings cfg;
};

std::vector<std::string> shipped_tasks() {
  std::vector<std::string> v;
  for (const auto& e : fs::directory_iterator(std::string(MBOT_SOURCE_DIR) + "/config/tasks"))
    if (e.path().extension() == ".toml") v.push_back(e.path().string());
  std::sort(v.begin(), v.end());
  return v;
}

void bind_task_settings(TasksArgs& a) {
  auto& s = a.cfg.settings;
  auto& r = a.run;
  s.bind("task", mission::task_machine_fields(r.machine));
  // the planner's flags would clash with the exploration's: its settings come from profiles
  s.bind("planner", planning::planner_fields(r.machine.planner).only_flags({}));
  s.bind("detector", forklift::pallet_detector_fields(r.detector));
  s.bind("camera", forklift::camera_fields(r.camera.model));
  s.bind("forklift", forklift::forklift_fields(r.forks));
  s.bind("slam", slam::slam_fields(r.explore.slam)
                     .without_flag("seed")
                     .without_flag("mode")
                     .without_flag("global_localization"));
  s.bind("exploration", planning::exploration_fields(r.explore.exploration));
  s.bind("controller", control::controller_fields(r.explore.ctrl).without_flag("mode"));
  s.bind("sim", sim::sim_fields(r.explore.sim));
  s.bind("mission", planning::mission_fields(r.explore.mission));
  a.cfg.default_profiles = {"detector/mbot", "camera/mbot",        "forklift/rack_pinion",
                            "slam/explore",  "controller/explore", "planner/mbot"};
}

struct Tally {
  int ok = 0, n = 0;
  double time_sum = 0;
};

int run_tasks(const TasksArgs& a) {
  std::vector<mission::TaskSpec> specs;
  for (const auto& f : a.files.empty() ? shipped_tasks() : a.files) {
    auto t = mission::load_task(f);
    if (a.task == 0 || static_cast<int>(t.kind) == a.task) specs.push_back(t);
  }
  if (specs.empty()) throw std::invalid_argument("eval tasks: no task file matches");
  std::vector<std::pair<size_t, int>> jobs;
  for (size_t i = 0; i < specs.size(); ++i)
    for (int s = a.first_seed; s < a.first_seed + a.seeds; ++s) jobs.push_back({i, s});
  std::vector<TaskReport> results;
  for (auto& r : run_parallel(
           jobs.size(), a.jobs,
           [&](size_t i) {
             return run_task(specs[jobs[i].first], static_cast<uint64_t>(jobs[i].second), a.run);
           },
           [](size_t, const TaskReport& r) {
             fmt::print(stderr, "tasks: {} seed {}: {} ({:.0f} s){}\n", r.task, r.seed,
                        r.success ? "success" : "FAILED", r.time_s,
                        r.success ? "" : " " + r.failure);
           }))
    results.push_back(std::move(*r));

  fmt::print("{:<22} {:>4} {:>7} {:>7} {:>9} {:>9} {:>4} {:>6} {:>5}  {}\n", "task", "seed",
             "success", "time_s", "home_err", "place_err", "coll", "pushes", "drops", "failure");
  json runs = json::array();
  std::map<std::string, Tally> per_file;
  std::map<int, Tally> per_task;
  double place_sum = 0, place_worst = 0;
  int place_n = 0;
  for (const auto& r : results) {
    fmt::print("{:<22} {:>4} {:>7} {:7.1f} {:9.3f} {:9.3f} {:>4} {:>6} {:>5}  {}\n", r.task, r.seed,
               r.success ? "yes" : "NO", r.time_s, r.home_err_m, r.placement_err_m, r.collisions,
               r.pushes, r.drops, r.failure);
    runs.push_back(report_json(r));
    for (auto* t : {&per_file[r.task], &per_task[r.task_number]})
      t->n++, t->ok += r.success, t->time_sum += r.time_s;
    if (r.placement_err_m >= 0) {
      place_sum += r.placement_err_m, ++place_n;
      place_worst = std::max(place_worst, r.placement_err_m);
    }
  }
  const double need[5] = {0, 1.0, 1.0, 0.95, 0.90};
  bool ok = true;
  for (const auto& [name, t] : per_file) {
    const auto& spec = *std::find_if(specs.begin(), specs.end(),
                                     [&](const mission::TaskSpec& s) { return s.name == name; });
    const int k = static_cast<int>(spec.kind);
    const bool met =
        t.ok >= need[k] * t.n - 1e-9 && (k != 4 || t.time_sum / std::max(1, t.n) <= 480.0);
    ok = ok && met;
    fmt::print("{}: {}/{} succeeded (needs {:.0f}%){}\n", name, t.ok, t.n, 100 * need[k],
               met ? "" : "  MISSED");
  }
  json rates = json::object();
  for (const auto& [k, t] : per_task) rates[std::to_string(k)] = double(t.ok) / std::max(1, t.n);
  if (place_n) {
    fmt::print("placement error: mean {:.3f} m, worst {:.3f} m over {} runs\n", place_sum / place_n,
               place_worst, place_n);
    ok = ok && place_sum / place_n <= 0.05 && place_worst <= 0.15;
  }
  write_json({{"runs", runs}, {"success_rate", rates}}, a.json_path);
  if (!a.png_dir.empty()) {
    fs::create_directories(a.png_dir);
    for (size_t i = 0; i < results.size(); ++i)
      if (jobs[i].second == a.first_seed) {
        const auto& spec = specs[jobs[i].first];
        save_task_png(spec, load_task_world(spec, results[i].seed), results[i],
                      a.png_dir + "/task_" + spec.name + ".png");
      }
  }
  return verdict("eval tasks", ok, "every task's success rate and the placement targets met");
}

int run_mission(const TasksArgs& a) {
  if (a.files.size() != 1) throw std::invalid_argument("mission: give one TASK_FILE");
  const auto spec = mission::load_task(a.files[0]);
  fmt::print("mission: task {} ({}) '{}', seed {}\n", static_cast<int>(spec.kind),
             mission::task_kind_name(spec.kind), spec.name, a.seed);
  const TaskReport r = run_task(spec, a.seed, a.run);
  mission::write_task_outputs(spec, load_task_world(spec, a.seed), r, a.out_dir);
  return r.success ? 0 : 1;
}

}  // namespace

void add_tasks_eval(CLI::App& app, EvalContext& ctx) {
  auto a = std::make_shared<TasksArgs>();
  bind_task_settings(*a);
  auto* sub = add_eval(app, ctx, "tasks",
                       "the competition tasks (config/tasks/*.toml) in simulation", a, run_tasks);
  sub->add_option("--task", a->task, "only this task (1-4)")->check(CLI::Range(1, 4));
  sub->add_option("--file", a->files, "task file(s); default: every config/tasks/*.toml");
  sub->add_option("--seeds", a->seeds, "seeds per task file")->check(CLI::Range(1, 1000));
  sub->add_option("--first-seed", a->first_seed, "seeds run from here")
      ->check(CLI::Range(1, 1000000));
  sub->add_option("--jobs", a->jobs, "runs in parallel (threads)")->check(CLI::Range(1, 64));

  auto m = std::make_shared<TasksArgs>();
  bind_task_settings(*m);
  m->png_dir.clear();
  auto* ms =
      add_eval(app, ctx, "mission", "run one task file and write its report", m, run_mission);
  ms->add_option("task_file", m->files, "the task (config/tasks/*.toml)")->required();
  ms->add_option("--seed", m->seed, "seed (1: the file as written)");
  ms->add_option("--out", m->out_dir, "output directory");
}

}  // namespace mbot::evals
