// Every shipped profile (config/<component>/*.toml) loads into its component without an error,
// and the launch files name only profiles that exist.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>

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
#include "sim/world.hpp"
#include "slam/slam_settings.hpp"
#include "viewer/viewer_settings.hpp"

namespace mbot {
namespace {

namespace fs = std::filesystem;

settings::Settings bind_all(slam::SlamOptions& a, control::FollowerOptions& b,
                            planning::ExplorationOptions& c, planning::PlannerOptions& d,
                            sim::SimConfig& e, fw::FirmwareConfig& f, planning::MissionOptions& g,
                            forklift::ForkliftOptions& h, forklift::PalletDetectorOptions& i,
                            forklift::CameraModel& j) {
  settings::Settings s;
  s.bind("slam", slam::slam_fields(a));
  s.bind("controller", control::controller_fields(b));
  s.bind("exploration", planning::exploration_fields(c));
  s.bind("planner", planning::planner_fields(d));
  s.bind("sim", sim::sim_fields(e));
  s.bind("firmware", fw::firmware_fields(f));
  s.bind("mission", planning::mission_fields(g));
  s.bind("forklift", forklift::forklift_fields(h));
  s.bind("detector", forklift::pallet_detector_fields(i));
  s.bind("camera", forklift::camera_fields(j));
  static mission::TaskMachineOptions task;  // not under test here: bound so [task] tables load
  s.bind("task", mission::task_machine_fields(task));
  static lidar::DriverOptions rplidar;  // likewise for [lidar]
  s.bind("lidar", lidar::driver_fields(rplidar));
  static board::LinkOptions link;  // and [board]
  s.bind("board", board::link_fields(link));
  static viewer::ViewerOptions viewer;  // and [viewer]
  s.bind("viewer", viewer::viewer_fields(viewer));
  return s;
}

TEST(Profiles, EveryShippedProfileLoadsAndPassesItsBounds) {
  int n = 0;
  for (const auto& comp : fs::directory_iterator(std::string(MBOT_SOURCE_DIR) + "/config")) {
    if (!comp.is_directory() || comp.path().filename() == "launch" ||
        comp.path().filename() == "tasks")  // task files, not settings (TaskFiles below)
      continue;
    for (const auto& f : fs::directory_iterator(comp.path())) {
      slam::SlamOptions a;
      control::FollowerOptions b;
      planning::ExplorationOptions c;
      planning::PlannerOptions d;
      sim::SimConfig e;
      fw::FirmwareConfig ff;
      planning::MissionOptions g;
      forklift::ForkliftOptions h;
      forklift::PalletDetectorOptions i;
      forklift::CameraModel j;
      auto s = bind_all(a, b, c, d, e, ff, g, h, i, j);
      EXPECT_NO_THROW(s.load(f.path().string())) << f.path();
      EXPECT_NO_THROW(s.apply()) << f.path();
      a.validate();
      ++n;
    }
  }
  EXPECT_GE(n, 10);
}

TEST(Profiles, TheSimulatorProfileIsWhatTheSlamEvaluationMeasured) {
  slam::SlamOptions o;
  settings::Settings s;
  s.bind("slam", slam::slam_fields(o));
  s.load("slam/explore");
  EXPECT_EQ(o.resolution, 0.025);  // from sim.toml, included
  // the simulated robot drifts as the real one since issue 12: the MBot's prior (not restated)
  EXPECT_EQ(o.matcher.prior_xy, slam::SlamOptions{}.matcher.prior_xy);
  EXPECT_EQ(o.freeze_after_scans, 8);
  EXPECT_EQ(o.pf.particles, slam::PfOptions{}.particles);  // not restated
}

TEST(Profiles, TheIdealSimulatorKeepsItsTightPrior) {
  slam::SlamOptions o;
  settings::Settings s;
  s.bind("slam", slam::slam_fields(o));
  s.load("slam/sim_ideal");
  EXPECT_EQ(o.resolution, 0.025);
  EXPECT_EQ(o.matcher.prior_xy, 0.002);
  EXPECT_EQ(o.matcher.prior_xy_per_m, 0.01);
}

TEST(Profiles, EveryShippedTaskFileLoadsAndItsWorldFits) {
  int n = 0;
  for (const auto& f : fs::directory_iterator(std::string(MBOT_SOURCE_DIR) + "/config/tasks")) {
    const auto t = mission::load_task(f.path().string());
    const auto world = sim::load_world_or_default(t.world_path);
    for (uint64_t seed : {1, 2, 3})
      EXPECT_NO_THROW(mission::task_world(t, world, seed)) << f.path();
    ++n;
  }
  EXPECT_GE(n, 4);
}

TEST(Profiles, LaunchFilesNameExistingProfiles) {
  const std::regex config(R"re("--config", "([^"]+)")re");
  const std::regex var(R"re(\n([A-Za-z_][A-Za-z0-9_]*) = "([^"]*)")re");
  std::vector<std::string> texts;
  std::map<std::string, std::string> vars;  // the profiles' [vars] defaults (includes share them)
  for (const auto& f : fs::directory_iterator(std::string(MBOT_SOURCE_DIR) + "/config/launch")) {
    std::ifstream in(f.path());
    texts.emplace_back((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (std::sregex_iterator it(texts.back().begin(), texts.back().end(), var), end; it != end;
         ++it)
      vars[(*it)[1]] = (*it)[2];
  }
  int n = 0;
  for (const auto& text : texts)
    for (std::sregex_iterator it(text.begin(), text.end(), config), end; it != end; ++it, ++n) {
      std::string name = (*it)[1];
      for (const auto& [k, v] : vars)
        for (size_t at; (at = name.find("${" + k + "}")) != std::string::npos;)
          name.replace(at, k.size() + 3, v);
      EXPECT_TRUE(fs::exists(settings::resolve_profile(name))) << name;
    }
  EXPECT_GE(n, 5);
}

}  // namespace
}  // namespace mbot
