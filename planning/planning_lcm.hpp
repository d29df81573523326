// LCM conversions of the planning components' messages (paths: common/messages_lcm.hpp).
#pragma once

#include <mbot_lcm_msgs/exploration_info_t.hpp>
#include <mbot_lcm_msgs/exploration_status_t.hpp>
#include <mbot_lcm_msgs/planner_status_t.hpp>

#include "planning/exploration.hpp"
#include "planning/planning_server.hpp"

namespace mbot::planning {
/// EXPLORATION_STATUS: the state with the course's status (in progress, complete, failed).
mbot_lcm_msgs::exploration_status_t status_to_lcm(const ExplorationOutput& out, int64_t utime,
                                                  int team);
/// EXPLORATION_INFO: reachable frontiers, target and message.
mbot_lcm_msgs::exploration_info_t info_to_lcm(const ExplorationOutput& out, int64_t utime);
/// PLANNER_STATUS for a request at request_utime answered at utime.
mbot_lcm_msgs::planner_status_t to_lcm(const PlanAnswer& a, int64_t utime, int64_t request_utime,
                                       double plan_ms);
}  // namespace mbot::planning
