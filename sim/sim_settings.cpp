// Simulator settings table (see sim_settings.hpp).
#include "sim/sim_settings.hpp"

namespace mbot::sim {

namespace {
settings::Fields motor_fields(MotorParams& m) {
  settings::Fields f;
  f.num("slope_pos", m.slope_pos, "", "duty per rad/s forward", 1e-6, 10)
      .num("intercept_pos", m.intercept_pos, "", "duty where a forward wheel starts", -1, 1)
      .num("slope_neg", m.slope_neg, "", "duty per rad/s backward", 1e-6, 10)
      .num("intercept_neg", m.intercept_neg, "", "duty where a backward wheel starts", -1, 1)
      .num("tau_s", m.tau_s, "", "s: first-order lag of the wheel speed", 1e-4, 10);
  return f;
}
}  // namespace

settings::Fields sim_fields(SimConfig& c) {
  settings::Fields f;
  f.num("wheel_radius_left", c.wheel_radius[0], "", "m: true left wheel radius", 1e-3, 1)
      .num("wheel_radius_right", c.wheel_radius[1], "", "m: true right wheel radius", 1e-3, 1)
      .num("track", c.track, "", "m: true wheel separation", 1e-3, 10)
      .num("body_radius", c.body_radius, "", "m: collision disk", 1e-3, 10)
      .num("ticks_per_rev", c.ticks_per_rev, "", "encoder ticks per wheel revolution", 1, 1e7)
      .nest("motor_left", motor_fields(c.motor[0]))
      .nest("motor_right", motor_fields(c.motor[1]))
      .num("pwm_hold_s", c.pwm_hold_s, "",
           "s the motor outputs hold a PWM without a new one (then low: the board's watchdog)",
           0.001, 10)
      .num("slip_std", c.slip_std, "", "relative ground-speed noise per wheel", 0, 1)
      .num("slip_tau_s", c.slip_tau_s, "", "s: correlation time of the slip", 1e-4, 100)
      .num("turn_scrub", c.turn_scrub, "", "relative extra heading loss in turns", 0, 1)
      .num("gyro_bias", c.gyro_bias, "", "rad/s", -1, 1)
      .num("gyro_scale", c.gyro_scale, "", "measured rate / true rate (1 = exact)", 0.5, 2)
      .num("gyro_noise_density", c.gyro_noise_density, "", "rad/s/sqrt(Hz)", 0, 1)
      .num("gyro_bias_walk", c.gyro_bias_walk, "", "rad/s/sqrt(s)", 0, 1)
      .num("accel_noise", c.accel_noise, "", "m/s^2 per sample", 0, 100)
      .num("lidar_beams", c.lidar_beams, "", "beams per revolution", 1, 100000)
      .num("lidar_rate_hz", c.lidar_rate_hz, "", "revolutions per second", 0.1, 100)
      .num("lidar_min_range", c.lidar_min_range, "", "m", 0, 100)
      .num("lidar_max_range", c.lidar_max_range, "", "m", 0.01, 1000)
      .num("lidar_range_noise", c.lidar_range_noise, "", "m: range noise std", 0, 10)
      .num("lidar_dropout", c.lidar_dropout, "", "probability a beam returns nothing", 0, 1)
      .num("lidar_mount_x", c.lidar_mount_x, "", "m: lidar ahead of the wheel axle", -1, 1)
      .flag("lidar_sees_pallets", c.lidar_sees_pallets, "",
            "the lidar sees pallets (mounted below their top)")
      .num("physics_dt_s", c.physics_dt_s, "", "s: physics step", 1e-5, 0.1)
      .num("control_hz", c.control_hz, "--control-hz", "encoder/IMU rate (the control tick)", 10,
           1000);
  return f;
}

}  // namespace mbot::sim
