// Shared pieces of the evaluation commands: worlds, the simulated robot's firmware, JSON output,
// the settings each evaluation binds, and the registration of `mbot_eval` subcommands.
#pragma once

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "common/settings.hpp"
#include "mbot_firmware/core/firmware.hpp"
#include "sim/simulator.hpp"
#include "sim/world.hpp"

namespace mbot::evals {

/// An empty 6 m x 6 m room with the robot in the middle (for square and step runs).
sim::World open_room(double size = 6.0);

/// Firmware configuration for the simulated MBot (nominal geometry, the loaded calibration): a
/// robot whose geometry nobody calibrated, whose odometry drifts as the real drive_square
/// robot's (eval drift).
fw::FirmwareConfig sim_firmware_config();
/// The same with the geometry calibrated to the simulated robot (its true wheel radii, its
/// effective track, track / (1 - turn scrub), and its gyro scale): what a team sets before tuning
/// and judging the control loops (eval step, eval square), so that those measure the loops, not the
/// geometry.
fw::FirmwareConfig calibrated_firmware_config(const sim::SimConfig& sim);

/// Writes JSON (creating the directory); nothing when path is empty.
void write_json(const nlohmann::json& j, const std::string& path);

/// What every evaluation gets from the program that runs it: wall time (for timing figures only;
/// the libraries read no clock) and its exit code.
struct EvalContext {
  std::function<double()> wall_s;  ///< seconds since an arbitrary start
  bool explore_trace = false;      ///< eval explore --trace (MBOT_EXPLORE_TRACE in the environment)
  int exit_code = 2;
};

/// An evaluation's settings: the components it binds, with their default profiles when no
/// --config is given. Lives as long as the evaluation's options (it refers to them).
struct EvalSettings {
  settings::Settings settings;
  std::vector<std::string> default_profiles;
  void apply();
};

/// What the evaluations on the simulated robot share: output paths, the seed, the robot model.
struct SimEvalArgs {
  std::string json_path, png_dir = "out/eval";
  uint64_t seed = 1;
  sim::SimConfig sim;
  EvalSettings cfg;
};

/// Runs run(i) for every i in [0, n) on `jobs` threads (the runs must be independent: each its
/// own world, robot and random numbers); done(i, result) is called as each finishes, one at a
/// time. Returns the results in order of i.
template <class Run, class Done>
auto run_parallel(size_t n, int jobs, Run run, Done done) {
  using Result = std::invoke_result_t<Run&, size_t>;
  std::vector<std::optional<Result>> results(n);
  std::atomic<size_t> next{0};
  std::mutex mu;
  auto worker = [&] {
    for (size_t i; (i = next++) < n;) {
      Result r = run(i);
      const std::lock_guard lock(mu);
      done(i, r);
      results[i] = std::move(r);
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < std::max(1, jobs); ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  return results;
}

/// Prints "NAME: met_text" or "NAME: TARGETS MISSED"; returns the exit code (0 or 1).
int verdict(const std::string& name, bool ok, const std::string& met_text);

/// Adds an evaluation's subcommand with --json, --png-dir (when Args has png_dir) and the flags of
/// the settings bound in args->cfg; its callback applies the settings and runs run(*args).
template <class Args>
CLI::App* add_eval(CLI::App& app, EvalContext& ctx, const std::string& name,
                   const std::string& help, std::shared_ptr<Args> args, int (*run)(const Args&)) {
  auto* sub = app.add_subcommand(name, help);
  sub->add_option("--json", args->json_path, "write results as JSON");
  if constexpr (requires { args->png_dir; })
    sub->add_option("--png-dir", args->png_dir, "directory for PNGs");
  args->cfg.settings.add_flags(*sub);
  sub->callback([args, run, &ctx] {
    args->cfg.apply();
    ctx.exit_code = run(*args);
  });
  return sub;
}

// Each evaluation adds its subcommand to `mbot_eval`; its callback runs it and sets ctx.exit_code
// (0: every target met, 1: a target missed; errors throw).
void add_square_eval(CLI::App& app, EvalContext& ctx);
void add_step_eval(CLI::App& app, EvalContext& ctx);
void add_odometry_eval(CLI::App& app, EvalContext& ctx);
void add_drift_eval(CLI::App& app, EvalContext& ctx);
void add_relations_eval(CLI::App& app, EvalContext& ctx);
void add_slam_eval(CLI::App& app, EvalContext& ctx);
void add_movingai_eval(CLI::App& app, EvalContext& ctx);
void add_astar_eval(CLI::App& app, EvalContext& ctx);
void add_explore_eval(CLI::App& app, EvalContext& ctx);
void add_tags_eval(CLI::App& app, EvalContext& ctx);
void add_pick_eval(CLI::App& app, EvalContext& ctx);
/// eval tasks and mission TASK_FILE (tasks_eval.cpp)
void add_tasks_eval(CLI::App& app, EvalContext& ctx);

}  // namespace mbot::evals
