// The [sim] settings table: the simulated robot and its sensors (SimConfig). Profiles:
// config/sim/*.toml (mbot: the defaults, estimated from the real BotLab logs).
#pragma once

#include "common/settings.hpp"
#include "sim/simulator.hpp"

namespace mbot::sim {
settings::Fields sim_fields(SimConfig& c);
}  // namespace mbot::sim
