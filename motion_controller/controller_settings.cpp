// Controller settings table (see controller_settings.hpp).
#include "motion_controller/controller_settings.hpp"

namespace mbot::control {

settings::Fields controller_fields(FollowerOptions& o) {
  settings::Fields f;
  f.choice("mode", "--mode", "rtr (rotate, translate, rotate) or smooth (carrot following)",
           {{"rtr", "smooth"},
            [&o] { return o.mode == Mode::kSmooth ? "smooth" : "rtr"; },
            [&o](const std::string& s) { o.mode = s == "smooth" ? Mode::kSmooth : Mode::kRtr; }})
      .num("kp_forward", o.kp_forward, "--kp-forward", "(m/s) per m of distance")
      .num("kp_turn", o.kp_turn, "--kp-turn", "(rad/s) per rad of heading error")
      .num("max_v", o.max_v, "--max-v", "m/s cap", 0.01, 5.0)
      .num("max_w", o.max_w, "--max-w", "rad/s cap", 0.01, 20.0)
      .num("min_v", o.min_v, "", "m/s floor while driving")
      .num("min_w", o.min_w, "", "rad/s floor while turning (the motor deadband)")
      .num("pos_tolerance", o.pos_tolerance, "--pos-tolerance", "m: waypoint reached", 1e-4, 1.0)
      .num("turn_tolerance", o.turn_tolerance, "", "rad: facing the waypoint, start driving")
      .num("heading_tolerance", o.heading_tolerance, "--heading-tolerance",
           "rad: final heading reached")
      .num("drive_realign", o.drive_realign, "", "rad: bearing drift that makes it turn again")
      .flag("final_heading", o.final_heading, "",
            "turn to each waypoint's theta (RTR) / the last one (smooth)")
      .num("lookahead", o.lookahead, "--lookahead", "m: smooth mode carrot distance")
      .num("stale_timeout_s", o.stale_timeout_s, "--stale-timeout",
           "s without a pose before stopping", 1e-3, 100)
      .num("idle_command_s", o.idle_command_s, "",
           "s of stop commands after a path ends; then quiet (others may drive)", 0, 1e6)
      .flag("guard", o.guard.enabled, "--no-guard",
            "cap the speed so the robot stops short of what the lidar sees in its way (the flag: "
            "off)")
      .num("guard_radius", o.guard.radius, "--guard-radius", "m: the body's radius about the axle",
           1e-3, 2.0)
      .num("guard_margin", o.guard.margin, "--guard-margin",
           "m kept between the body and a scan point in its way", 0, 1.0)
      .num("guard_decel", o.guard.decel, "", "m/s^2 the guard assumes the robot brakes at", 1e-3,
           100)
      .num("guard_latency_s", o.guard.latency_s, "", "s from a command to the wheels following it",
           0, 2.0)
      .num("lidar_min_range", o.guard.min_range, "",
           "m: the lidar's blind zone; points seen before are remembered inside it", 0, 2.0)
      .num("lidar_x", o.guard.lidar_x, "", "m: the lidar ahead of the axle", -1.0, 1.0)
      .num("scan_angle_sign", o.guard.angle_sign, "",
           "world angle = heading + sign * beam angle (-1: the RPLidar, clockwise)", -1.0, 1.0);
  return f;
}

}  // namespace mbot::control
