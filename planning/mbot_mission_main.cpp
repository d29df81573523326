// mbot_mission: the explore-and-return mission monitor of `./mbot demo`. It watches the stack
// (sim, firmware, controller, slam, exploration) until EXPLORATION_STATUS says COMPLETED or FAILED,
// then writes DIR (default out/demo/; planning/mission.hpp): map.png, frontiers.png,
// frontiers.csv, map.pgm/.yaml, map.map, report.json.
// Exits 0 when the mission completed at home (true pose within --success-radius of the start)
// without collisions, 1 when it did not, 2 on errors.
//   subscribes TRUE_POSE, SIM_COLLISION, SLAM_MAP, SLAM_POSE, EXPLORATION_STATUS, EXPLORATION_INFO,
//              MBOT_TIMESYNC (acknowledged in lockstep)
//   settings   [mission] and [exploration] (its max_time_s is the mission's limit) of --config
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>

#include "common/process_lcm.hpp"
#include "planning/mission_lcm.hpp"
#include "planning/planning_settings.hpp"

int main(int argc, char** argv) {
  using namespace mbot;
  using namespace mbot::planning;
  MissionOptions mo;
  ExplorationOptions eo;
  std::string out_dir = "out/demo", world_path;
  double wall_limit_min = 60;
  auto options = [&](CLI::App& app, settings::Settings& s) {
    s.bind("mission", mission_fields(mo).setter(
                          "--timeout", "s of sim time before giving up (= --max-time)",
                          [&eo](double t) { eo.max_time_s = t; }, 1, 1e7));
    s.bind("exploration", exploration_fields(eo).only_flags({"max_time_s"}));
    app.add_option("--out", out_dir, "output directory");
    app.add_option("--world", world_path, "world file the sim runs (default: the embedded maze)");
    app.add_option("--wall-limit", wall_limit_min, "minutes of wall time before giving up")
        ->check(CLI::PositiveNumber);
  };
  return run_process(
      argc, argv, {"mission", "MBot explore-and-return mission monitor"}, options,
      [&](const ProcessFlags& pf) {
        const sim::World world = sim::load_world_or_default(world_path);
        Bus bus(pf.url);
        const auto& stop_requested = install_stop_signals();
        MissionRecord rec(world);
        subscribe_mission(bus, rec, pf.lockstep);
        spdlog::info("mission: exploring '{}' and returning home; output in {}", world.name,
                     out_dir);
        const auto wall_start = std::chrono::steady_clock::now();
        auto wall_s = [&] {
          return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start)
              .count();
        };
        int64_t last_report = 0;
        std::string why_stopped;
        while (!stop_requested && !rec.done()) {
          bus.handle(20);
          if (rec.now_us() - last_report >= 30'000'000) {
            last_report = rec.now_us();
            spdlog::info("mission: t={:.0f} s, driven {:.1f} m, {} frontier updates, collisions {}",
                         rec.now_us() * 1e-6, rec.distance_m(), rec.frontier_updates(),
                         rec.collisions());
          }
          if (rec.now_us() * 1e-6 > eo.max_time_s)
            why_stopped = fmt::format("not finished after {:.0f} s of sim time", eo.max_time_s);
          else if (wall_s() > wall_limit_min * 60)
            why_stopped = "wall-time limit (is the sim running?)";
          if (!why_stopped.empty()) break;
        }
        if (stop_requested && !rec.done()) why_stopped = "interrupted";
        if (!why_stopped.empty()) spdlog::error("mission: {}", why_stopped);
        rec.write(out_dir, mo, why_stopped, wall_s());
        fmt::print(
            "demo: {}: {} in {:.0f} s of sim time, driven {:.1f} m, coverage {:.1f}%, home error "
            "{:.3f} m, {} collisions\n      wrote {}/map.png, frontiers.png, frontiers.csv, "
            "report.json\n",
            rec.success(mo) ? "SUCCESS" : "FAILED", rec.state_name(), rec.now_us() * 1e-6,
            rec.distance_m(), 100 * rec.coverage(mo), rec.home_err_m(), rec.collisions(), out_dir);
        return rec.success(mo) ? 0 : 1;
      });
}
