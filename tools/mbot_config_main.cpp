// mbot_config (./mbot config): prints the effective settings of one component, as the processes
// and evaluations would run with them: the options struct's defaults, then the --config profiles,
// then the flags, checked like at start-up. The output is itself a profile (TOML), each value
// with its flag and meaning.
//   ./mbot config show COMPONENT [--config FILE]... [flags]
//   COMPONENT: slam, controller, exploration, planner, sim, firmware, mission, forklift, detector,
//              camera
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include "board/board_link.hpp"
#include "common/settings.hpp"
#include "forklift/camera_model.hpp"
#include "forklift/forklift.hpp"
#include "forklift/pallet_detector.hpp"
#include "lidar/rplidar_driver.hpp"
#include "mbot_firmware/firmware_settings.hpp"
#include "mission/task.hpp"
#include "mission/task_machine.hpp"
#include "motion_controller/controller_settings.hpp"
#include "planning/mission.hpp"
#include "planning/planning_settings.hpp"
#include "sim/sim_settings.hpp"
#include "slam/slam_settings.hpp"
#include "viewer/viewer_settings.hpp"

int main(int argc, char** argv) {
  using namespace mbot;
  const auto& names = settings::known_components();
  if (argc < 3 || std::string(argv[1]) != "show") {
    std::cerr << fmt::format(
        "usage: mbot_config show COMPONENT [--config FILE]... [flags]\n"
        "  COMPONENT: {}\n",
        fmt::join(names, ", "));
    return 2;
  }
  const std::string component = argv[2];
  slam::SlamOptions slam;
  control::FollowerOptions controller;
  planning::ExplorationOptions exploration;
  planning::PlannerOptions planner;
  sim::SimConfig sim;
  fw::FirmwareConfig firmware;
  planning::MissionOptions mission;
  forklift::ForkliftOptions forklift;
  forklift::PalletDetectorOptions detector;
  forklift::CameraModel camera;
  mission::TaskMachineOptions task;
  lidar::DriverOptions rplidar;
  board::LinkOptions link;
  viewer::ViewerOptions viewer;
  if (!settings::is_known_component(component)) {
    std::cerr << fmt::format("mbot config: unknown component '{}' (one of: {})\n", component,
                             fmt::join(names, ", "));
    return 2;
  }
  settings::Settings cfg;
  if (component == "slam") cfg.bind(component, slam::slam_fields(slam));
  if (component == "controller") cfg.bind(component, control::controller_fields(controller));
  if (component == "exploration") cfg.bind(component, planning::exploration_fields(exploration));
  if (component == "planner") cfg.bind(component, planning::planner_fields(planner));
  if (component == "sim") cfg.bind(component, sim::sim_fields(sim));
  if (component == "firmware") cfg.bind(component, fw::firmware_fields(firmware));
  if (component == "mission") cfg.bind(component, planning::mission_fields(mission));
  if (component == "forklift") cfg.bind(component, forklift::forklift_fields(forklift));
  if (component == "detector") cfg.bind(component, forklift::pallet_detector_fields(detector));
  if (component == "camera") cfg.bind(component, forklift::camera_fields(camera));
  if (component == "task") cfg.bind(component, mission::task_machine_fields(task));
  if (component == "lidar") cfg.bind(component, lidar::driver_fields(rplidar));
  if (component == "board") cfg.bind(component, board::link_fields(link));
  if (component == "viewer") cfg.bind(component, viewer::viewer_fields(viewer));
  CLI::App app{"the effective settings of " + component};
  cfg.add_flags(app);
  try {
    app.parse(argc - 2, argv + 2);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    cfg.apply();
    std::cout << cfg.show();
  } catch (const std::exception& e) {
    std::cerr << "mbot config: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
