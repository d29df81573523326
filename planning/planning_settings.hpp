// The settings tables of the planning components: [exploration] (ExplorationOptions) and
// [planner] (PlannerOptions, the motion planning server). Profiles: config/exploration/*.toml,
// config/planner/*.toml.
#pragma once

#include "common/settings.hpp"
#include "planning/exploration.hpp"
#include "planning/planning_server.hpp"

namespace mbot::planning {
settings::Fields exploration_fields(ExplorationOptions& o);
settings::Fields planner_fields(PlannerOptions& o);
}  // namespace mbot::planning
