// The mission monitor's subscriptions (see mission_lcm.hpp).
#include "planning/mission_lcm.hpp"

#include <mbot_lcm_msgs/exploration_info_t.hpp>
#include <mbot_lcm_msgs/exploration_status_t.hpp>
#include <mbot_lcm_msgs/occupancy_grid_t.hpp>
#include <mbot_lcm_msgs/pose_xyt_t.hpp>
#include <mbot_lcm_msgs/sim_collision_t.hpp>
#include <mbot_lcm_msgs/timestamp_t.hpp>

#include "common/messages_lcm.hpp"
#include "common/occupancy_grid_lcm.hpp"

namespace mbot::planning {

void subscribe_mission(Bus& bus, MissionRecord& rec, const std::string& lockstep) {
  bus.subscribe<mbot_lcm_msgs::pose_xyt_t>("TRUE_POSE", [&](const auto& m) {
    const auto p = from_lcm(m);
    rec.on_truth(p.utime, p.pose);
  });
  for (const char* ch : {"MBOT_MOTOR_COMMAND", "MBOT_WHEEL_PWM"})  // how fast it stops without
    bus.subscribe_raw(ch,
                      [&rec](const std::string& c, const uint8_t*, size_t) { rec.on_command(c); });
  bus.subscribe<mbot_lcm_msgs::pose_xyt_t>(
      "SLAM_POSE", [&](const auto& m) { rec.on_slam_pose(from_lcm(m).pose); });
  bus.subscribe<mbot_lcm_msgs::sim_collision_t>(
      "SIM_COLLISION", [&](const auto& m) { rec.on_collisions(m.total_collisions); });
  bus.subscribe<mbot_lcm_msgs::occupancy_grid_t>("SLAM_MAP", [&](const auto& m) {
    try {
      rec.on_map(grid_from_lcm(m));
    } catch (const std::exception& e) {
      spdlog::warn("mission: {}", e.what());
    }
  });
  bus.subscribe<mbot_lcm_msgs::exploration_status_t>("EXPLORATION_STATUS", [&](const auto& m) {
    if (rec.on_state(m.state))
      spdlog::info("mission: t={:.1f} s exploration {}", m.utime * 1e-6, rec.state_name());
  });
  bus.subscribe<mbot_lcm_msgs::exploration_info_t>("EXPLORATION_INFO", [&](const auto& m) {
    std::vector<std::pair<double, double>> goals;
    for (size_t i = 0; i < m.frontier_x.size() && i < m.frontier_y.size(); ++i)
      goals.push_back({m.frontier_x[i], m.frontier_y[i]});
    rec.on_frontiers(m.utime * 1e-6, goals);
    rec.on_message(m.utime * 1e-6, m.message);
  });
  bus.subscribe<mbot_lcm_msgs::timestamp_t>("MBOT_TIMESYNC", [&bus, &rec, lockstep](const auto& m) {
    rec.on_time(m.utime);
    publish_ack(bus, "SIM_ACK", m.utime, lockstep);
  });
}

}  // namespace mbot::planning
