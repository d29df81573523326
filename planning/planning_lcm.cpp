// LCM conversions of the planning messages.
#include "planning/planning_lcm.hpp"

namespace mbot::planning {

mbot_lcm_msgs::exploration_status_t status_to_lcm(const ExplorationOutput& out, int64_t utime,
                                                  int team) {
  mbot_lcm_msgs::exploration_status_t st{};
  st.utime = utime;
  st.team_number = team;
  st.state = static_cast<int8_t>(out.state);
  st.status = out.state == ExploreState::kCompleted ? st.STATUS_COMPLETE
              : out.state == ExploreState::kFailed  ? st.STATUS_FAILED
                                                    : st.STATUS_IN_PROGRESS;
  return st;
}

mbot_lcm_msgs::exploration_info_t info_to_lcm(const ExplorationOutput& out, int64_t utime) {
  mbot_lcm_msgs::exploration_info_t info{};
  info.utime = utime;
  info.state = static_cast<int8_t>(out.state);
  for (auto [x, y] : out.frontier_goals)
    info.frontier_x.push_back(static_cast<float>(x)),
        info.frontier_y.push_back(static_cast<float>(y));
  info.num_frontiers = static_cast<int32_t>(info.frontier_x.size());
  info.target_x = static_cast<float>(out.target_x);
  info.target_y = static_cast<float>(out.target_y);
  info.message = out.message;
  return info;
}

mbot_lcm_msgs::planner_status_t to_lcm(const PlanAnswer& a, int64_t utime, int64_t request_utime,
                                       double plan_ms) {
  mbot_lcm_msgs::planner_status_t st{};
  st.utime = utime;
  st.request_utime = request_utime;
  st.found = a.found;
  st.reason = a.reason;
  st.expansions = static_cast<decltype(st.expansions)>(a.expansions);
  st.plan_ms = static_cast<float>(plan_ms);
  st.path_length = static_cast<int32_t>(a.path.size());
  st.min_clearance_m = static_cast<float>(a.min_clearance_m);
  return st;
}

}  // namespace mbot::planning
