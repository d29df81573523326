// The [firmware] settings table (FirmwareConfig: geometry, odometry fusion, watchdog, loops) and
// the default motor calibration file. Profiles: config/firmware/*.toml.
#pragma once

#include <string>

#include "common/settings.hpp"
#include "mbot_firmware/core/firmware.hpp"

namespace mbot::fw {
settings::Fields firmware_fields(FirmwareConfig& c);
/// config/motor_calibration.toml under the source tree (what ./mbot calibrate writes).
std::string default_calibration_path();
/// That file's calibration when it exists (source = its path), else the built-in defaults
/// (source = "built-in defaults", not flagged as loaded).
MotorCalibration default_calibration(std::string* source = nullptr);
}  // namespace mbot::fw
