// Shared evaluation helpers.
#include "tools/eval_common.hpp"

#include <fstream>
#include <sstream>

#include "mbot_firmware/calibration.hpp"

namespace mbot::tools {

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

fw::MotorCalibration default_calibration(std::string* source) {
  const std::string path = std::string(MBOT_SOURCE_DIR) + "/config/motor_calibration.toml";
  if (std::filesystem::exists(path)) {
    if (source) *source = path;
    return fw::load_calibration(path);
  }
  if (source) *source = "built-in defaults";
  return {};
}

fw::FirmwareConfig sim_firmware_config() {
  fw::FirmwareConfig c;
  c.calibration = default_calibration();
  return c;
}

}  // namespace mbot::tools
