// 2D simulator of an MBot-class robot: differential drive with per-motor affine PWM->speed maps
// (separate forward/reverse slopes and intercepts, deadband, first-order lag), wheel slip, wall
// collisions, quadrature encoders, an IMU with gyro bias and noise, and an RPLidar-A1-like
// scanner whose beams are each taken at their own time while the robot moves.
//
// Pure library: time advances only through step(), randomness comes from the seed. Default noise
// values are estimated from the real BotLab logs (docs/real-data.md).
#pragma once

#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "common/geometry.hpp"
#include "common/laser_scan.hpp"
#include "sim/world.hpp"

namespace mbot::sim {

/// True behaviour of one motor+wheel: steady-state wheel speed for a duty d is
/// (d - intercept) / slope beyond the intercept in each direction, zero inside the deadband.
struct MotorParams {
  double slope_pos = 0.070, intercept_pos = 0.060;  // duty per rad/s, duty
  double slope_neg = 0.070, intercept_neg = -0.060;
  double tau_s = 0.04;  ///< first-order lag of the wheel speed
};

struct SimConfig {
  // Geometry: true values. The wheel radii, the turn scrub and the gyro scale are the BotLab
  // drive_square robot's against the firmware's nominal 0.042 m wheels and 0.16 m track
  // (`./mbot eval drift`, docs/real-data.md); config/sim/ideal.toml is the kinder robot of
  // before (radii within 0.5% of nominal, 1% scrub, exact gyro scale).
  double wheel_radius[2] = {0.0411, 0.0408};
  double track = 0.161;
  double body_radius = 0.10;
  double ticks_per_rev = 1632.0;
  // Motors: the BotLab report's Table II means (left = motor 1, right = motor 2).
  MotorParams motor[2] = {{0.067, 0.066, 0.072, -0.058, 0.04}, {0.072, 0.056, 0.065, -0.070, 0.04}};
  /// The motor outputs hold a PWM this long (s) without a new one; then they go low (the
  /// board's hardware watchdog resets a stalled microcontroller). Applies to MBOT_WHEEL_PWM.
  double pwm_hold_s = 0.25;
  double slip_std = 0.002;  ///< relative ground-speed noise per wheel (correlated)
  double slip_tau_s = 0.2;
  /// Relative heading loss in turns: the effective track is track / (1 - turn_scrub) (measured:
  /// 0.208 m for the 0.161 m track)
  double turn_scrub = 0.225;
  // IMU
  double gyro_bias = 0.0021;            ///< rad/s (measured: 0.12 deg/s, sweep_convex log)
  double gyro_scale = 1.009;            ///< measured rate / true rate (measured: drive_square)
  double gyro_noise_density = 0.00037;  ///< rad/s/sqrt(Hz) (measured: 0.0013 rad/s at 25 Hz)
  double gyro_bias_walk = 0.00002;      ///< rad/s/sqrt(s)
  double accel_noise = 0.025;           ///< m/s^2 per sample (measured)
  // Lidar
  int lidar_beams = 300;
  double lidar_rate_hz = 8.0;
  double lidar_min_range = 0.15, lidar_max_range = 12.0;
  double lidar_range_noise = 0.022;  ///< m (measured: 0.023 m incl. the log's 1 cm rounding)
  double lidar_dropout =
      0.01;                    ///< probability a beam returns nothing (dropped, as the driver does)
  double lidar_mount_x = 0.0;  ///< lidar offset from the wheel axle, forward
  bool lidar_sees_pallets = false;  ///< the lidar is mounted above the pallets; true: a low lidar
  // Time
  double physics_dt_s = 0.001;
  double control_hz = 100.0;  ///< encoder/IMU rate: the firmware's control tick
};

/// A rectangle on the floor the lidar sees besides the walls (a pallet, when the lidar is low).
struct LidarBox {
  double x = 0, y = 0, theta = 0, half_x = 0, half_y = 0;
};

struct ImuReading {
  int64_t utime = 0;
  float gyro[3] = {0, 0, 0};
  float accel[3] = {0, 0, 0};
  float yaw = 0.0f;  ///< integrated gyro (with its bias), like an IMU's on-board attitude
};

class Simulator {
 public:
  Simulator(World world, const SimConfig& cfg, uint64_t seed);

  /// Duty per wheel in [-1, 1] (clamped; NaN treated as 0), held until changed.
  void set_pwm(double left, double right);
  /// Advances physics by one physics_dt.
  void step();
  /// Advances to the given time (multiple physics steps).
  void advance_to(int64_t utime);

  int64_t now_us() const { return now_us_; }
  const Pose2& true_pose() const { return pose_; }
  void set_pose(const Pose2& p) { pose_ = p; }
  /// Cumulative ticks (quadrature, forward positive).
  int64_t ticks(int wheel) const;
  ImuReading imu();
  /// A finished lidar revolution, once per 1/rate.
  std::optional<LaserScan> take_scan();
  int collisions() const { return collisions_; }
  bool in_contact() const { return in_contact_; }
  /// True body velocity from the true wheel speeds (no slip): what the wheel loops control.
  double wheel_v() const;
  double wheel_w() const;
  /// True body velocity over the ground (includes slip).
  double ground_v() const { return ground_v_; }
  double ground_w() const { return ground_w_; }
  double wheel_speed(int i) const { return omega_[i]; }
  const World& world() const { return world_; }
  const SimConfig& config() const { return cfg_; }
  /// Boxes the lidar sees from now on (replacing the previous ones).
  void set_lidar_boxes(std::vector<LidarBox> boxes) { boxes_ = std::move(boxes); }
  /// Distance along a ray to the first occupied cell or lidar box (max_range if none).
  double raycast(double x, double y, double angle, double max_range) const;
  /// True when a disk of the body radius at (x, y) overlaps an occupied cell.
  bool collides(double x, double y) const;

 private:
  double steady_speed(int i, double duty) const;

  double raycast_boxes(double x, double y, double angle, double max_range) const;

  World world_;
  SimConfig cfg_;
  std::vector<LidarBox> boxes_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> gauss_{0.0, 1.0};
  std::uniform_real_distribution<double> uni_{0.0, 1.0};
  int64_t now_us_ = 0;
  int64_t step_us_;
  Pose2 pose_;
  double duty_[2] = {0, 0};
  double omega_[2] = {0, 0};
  double wheel_angle_[2] = {0, 0};
  double slip_[2] = {0, 0};
  double bias_;
  double yaw_ = 0.0;
  double ground_v_ = 0.0, ground_w_ = 0.0, prev_v_ = 0.0;
  int collisions_ = 0;
  bool in_contact_ = false;
  // lidar state
  int64_t scan_period_us_;
  int64_t beam_period_us_;
  int64_t next_beam_us_ = 0;
  int beam_index_ = 0;
  LaserScan building_;
  std::optional<LaserScan> ready_;
  double gyro_sample_sum_ = 0.0;
  int gyro_samples_ = 0;
  double true_w_sum_ = 0.0;
  double accel_sum_[2] = {0, 0};
};

}  // namespace mbot::sim
