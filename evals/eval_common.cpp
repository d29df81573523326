// Shared evaluation helpers.
#include "evals/eval_common.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/json_text.hpp"
#include "mbot_firmware/firmware_settings.hpp"

namespace mbot::evals {

sim::World open_room(double size) {
  std::ostringstream t;
  const double h = size / 2;
  t << "name = \"open_room\"\n[map]\nsize = [" << size + 1 << ", " << size + 1 << "]\norigin = ["
    << -h - 0.5 << ", " << -h - 0.5 << "]\nresolution = 0.05\nwall_thickness = 0.1\nwalls = [["
    << -h << "," << -h << "," << h << "," << -h << "],[" << h << "," << -h << "," << h << "," << h
    << "],[" << h << "," << h << "," << -h << "," << h << "],[" << -h << "," << h << "," << -h
    << "," << -h << "]]\n[start]\npose = [0.0, 0.0, 0.0]\n";
  return sim::parse_world(t.str(), ".", "open_room");
}

fw::FirmwareConfig sim_firmware_config() {
  fw::FirmwareConfig c;
  c.calibration = fw::default_calibration();
  return c;
}

fw::FirmwareConfig calibrated_firmware_config(const sim::SimConfig& sim) {
  fw::FirmwareConfig c = sim_firmware_config();
  c.geometry.wheel_radius[0] = static_cast<float>(sim.wheel_radius[0]);
  c.geometry.wheel_radius[1] = static_cast<float>(sim.wheel_radius[1]);
  c.geometry.track = static_cast<float>(sim.track / (1.0 - sim.turn_scrub));
  c.geometry.ticks_per_rev = static_cast<float>(sim.ticks_per_rev);
  c.odometry.gyro_scale = static_cast<float>(sim.gyro_scale);
  return c;
}

void write_json(const nlohmann::json& j, const std::string& path) {
  if (path.empty()) return;
  if (auto dir = std::filesystem::path(path).parent_path(); !dir.empty())
    std::filesystem::create_directories(dir);
  std::ofstream(path) << json_text(j) << "\n";
}

int verdict(const std::string& name, bool ok, const std::string& met_text) {
  fmt::print("{}: {}\n", name, ok ? met_text : "TARGETS MISSED");
  return ok ? 0 : 1;
}

void EvalSettings::apply() {
  // with no --config, each default profile; flags override either way
  settings.apply(default_profiles);
}

}  // namespace mbot::evals
