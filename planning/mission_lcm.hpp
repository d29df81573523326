// The mission monitor's subscriptions: what it hears goes into a MissionRecord.
#pragma once

#include <string>

#include "common/bus_lcm.hpp"
#include "planning/mission.hpp"

namespace mbot::planning {
/// TRUE_POSE, SLAM_POSE, SIM_COLLISION, SLAM_MAP, EXPLORATION_STATUS, EXPLORATION_INFO and
/// MBOT_TIMESYNC (acknowledged on SIM_ACK as `lockstep` when it is not empty).
void subscribe_mission(Bus& bus, MissionRecord& rec, const std::string& lockstep);
}  // namespace mbot::planning
