// Settings profiles (config/*/*.toml): the tables of every component, includes, bounds.
#include "board/board_link.hpp"
#include "common/settings.hpp"
#include "fuzz/fuzz_input.hpp"
#include "motion_controller/controller_settings.hpp"
#include "planning/planning_settings.hpp"
#include "sim/sim_settings.hpp"
#include "slam/slam_settings.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace mbot;
  const auto path = fuzz::as_file({data, size}, "profile.toml");
  slam::SlamOptions slam;
  control::FollowerOptions controller;
  planning::ExplorationOptions exploration;
  planning::PlannerOptions planner;
  sim::SimConfig sim;
  board::LinkOptions link;
  settings::Settings cfg;
  cfg.bind("slam", slam::slam_fields(slam));
  cfg.bind("controller", control::controller_fields(controller));
  cfg.bind("exploration", planning::exploration_fields(exploration));
  cfg.bind("planner", planning::planner_fields(planner));
  cfg.bind("sim", sim::sim_fields(sim));
  cfg.bind("board", board::link_fields(link));
  fuzz::expect_clean([&] {
    cfg.load(path);
    cfg.apply(std::vector<std::string>{});
  });
  return 0;
}
