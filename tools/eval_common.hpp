// Shared pieces of the evaluation and calibration commands: worlds, configuration, output paths.
#pragma once

#include <filesystem>
#include <string>

#include "mbot_firmware/core/firmware.hpp"
#include "sim/world.hpp"

namespace mbot::tools {

/// An empty 6 m x 6 m room with the robot in the middle (for square and step runs).
sim::World open_room(double size = 6.0);

/// The calibration the firmware loads: config/motor_calibration.toml under the repo root if it
/// exists (else the built-in defaults, flagged as not loaded).
fw::MotorCalibration default_calibration(std::string* source = nullptr);

/// Firmware configuration for the simulated MBot (nominal geometry, loaded calibration).
fw::FirmwareConfig sim_firmware_config();

}  // namespace mbot::tools
