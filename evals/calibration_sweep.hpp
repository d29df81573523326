// The calibration's PWM sweep (`./mbot calibrate`): one fresh simulated robot whose motors
// differ a little (3% spread, as the BotLab report's std) and whose wheels slip with the seed,
// held at each duty until the wheels settle, then measured from the encoder ticks. The raw PWM
// bypasses the firmware.
#pragma once

#include <vector>

#include "mbot_firmware/calibration.hpp"
#include "sim/simulator.hpp"

namespace mbot::evals {
std::vector<fw::SweepPoint> pwm_sweep(const sim::SimConfig& base, uint64_t seed,
                                      const std::vector<double>& duties, double settle_s,
                                      double measure_s);
}  // namespace mbot::evals
