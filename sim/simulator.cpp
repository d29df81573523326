// Simulator physics and sensors.
#include "sim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace mbot::sim {

Simulator::Simulator(World world, const SimConfig& cfg, uint64_t seed)
    : world_(std::move(world)),
      cfg_(cfg),
      rng_(seed),
      step_us_(static_cast<int64_t>(std::llround(cfg.physics_dt_s * 1e6))),
      pose_(world_.start),
      bias_(cfg.gyro_bias),
      scan_period_us_(static_cast<int64_t>(std::llround(1e6 / cfg.lidar_rate_hz))),
      beam_period_us_(scan_period_us_ / std::max(1, cfg.lidar_beams)) {
  yaw_ = pose_.theta;
}

void Simulator::set_pwm(double l, double r) {
  duty_[0] = std::isfinite(l) ? std::clamp(l, -1.0, 1.0) : 0.0;
  duty_[1] = std::isfinite(r) ? std::clamp(r, -1.0, 1.0) : 0.0;
}

double Simulator::steady_speed(int i, double d) const {
  const auto& m = cfg_.motor[i];
  if (d > m.intercept_pos) return (d - m.intercept_pos) / m.slope_pos;
  if (d < m.intercept_neg) return (d - m.intercept_neg) / m.slope_neg;
  return 0.0;  // deadband: static friction holds the wheel
}

int64_t Simulator::ticks(int i) const {
  return static_cast<int64_t>(std::floor(wheel_angle_[i] / (2.0 * kPi) * cfg_.ticks_per_rev));
}

double Simulator::wheel_v() const {
  return 0.5 * (cfg_.wheel_radius[0] * omega_[0] + cfg_.wheel_radius[1] * omega_[1]);
}
double Simulator::wheel_w() const {
  return (cfg_.wheel_radius[1] * omega_[1] - cfg_.wheel_radius[0] * omega_[0]) / cfg_.track;
}

bool Simulator::collides(double x, double y) const {
  const auto& g = world_.map;
  const double r = cfg_.body_radius;
  for (int cy = g.cell_y(y - r); cy <= g.cell_y(y + r); ++cy) {
    for (int cx = g.cell_x(x - r); cx <= g.cell_x(x + r); ++cx) {
      if (g.in_bounds(cx, cy) && g.at(cx, cy) <= 0) continue;
      // nearest point of the cell to the center
      const double x0 = g.origin_x + cx * g.resolution, y0 = g.origin_y + cy * g.resolution;
      const double nx = std::clamp(x, x0, x0 + g.resolution),
                   ny = std::clamp(y, y0, y0 + g.resolution);
      if (std::hypot(nx - x, ny - y) < r) return true;
    }
  }
  return false;
}

double Simulator::raycast_boxes(double x, double y, double angle, double max_range) const {
  double best = max_range;
  for (const LidarBox& b : boxes_) {
    // The ray in the box's frame, against its slabs.
    const double c = std::cos(b.theta), s = std::sin(b.theta);
    const double ox = c * (x - b.x) + s * (y - b.y), oy = -s * (x - b.x) + c * (y - b.y);
    const double dx = std::cos(angle - b.theta), dy = std::sin(angle - b.theta);
    double t0 = 0.0, t1 = best;
    bool hit = true;
    for (const auto& [o, d, h] : {std::tuple{ox, dx, b.half_x}, std::tuple{oy, dy, b.half_y}}) {
      if (std::abs(d) < 1e-12) {
        if (std::abs(o) > h) hit = false;
        continue;
      }
      double ta = (-h - o) / d, tb = (h - o) / d;
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta), t1 = std::min(t1, tb);
    }
    if (hit && t0 <= t1 && t0 < best) best = t0;
  }
  return best;
}

double Simulator::raycast(double x, double y, double angle, double max_range) const {
  if (!boxes_.empty()) {
    const double b = raycast_boxes(x, y, angle, max_range);
    if (b < max_range) max_range = b;  // the grid only matters before the box
  }
  // Amanatides-Woo grid traversal.
  const auto& g = world_.map;
  const double dx = std::cos(angle), dy = std::sin(angle);
  int cx = g.cell_x(x), cy = g.cell_y(y);
  const int step_x = dx > 0 ? 1 : -1, step_y = dy > 0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  const double bx = g.origin_x + (cx + (step_x > 0 ? 1 : 0)) * g.resolution;
  const double by = g.origin_y + (cy + (step_y > 0 ? 1 : 0)) * g.resolution;
  double t_max_x = dx != 0 ? (bx - x) / dx : inf, t_max_y = dy != 0 ? (by - y) / dy : inf;
  const double t_dx = dx != 0 ? g.resolution / std::abs(dx) : inf;
  const double t_dy = dy != 0 ? g.resolution / std::abs(dy) : inf;
  double t = 0.0;
  while (t <= max_range) {
    if (!g.in_bounds(cx, cy)) return max_range;
    if (g.at(cx, cy) > 0) return t;
    if (t_max_x < t_max_y) {
      t = t_max_x;
      t_max_x += t_dx;
      cx += step_x;
    } else {
      t = t_max_y;
      t_max_y += t_dy;
      cy += step_y;
    }
  }
  return max_range;
}

void Simulator::step() {
  const double dt = cfg_.physics_dt_s;
  // Motors: first-order lag toward the steady-state speed of the applied duty.
  for (int i = 0; i < 2; ++i) {
    const double target = steady_speed(i, duty_[i]);
    const double a = 1.0 - std::exp(-dt / cfg_.motor[i].tau_s);
    omega_[i] += a * (target - omega_[i]);
    if (steady_speed(i, duty_[i]) == 0.0 && std::abs(omega_[i]) < 0.02) omega_[i] = 0.0;
    wheel_angle_[i] += omega_[i] * dt;
    // correlated slip noise
    const double b = std::exp(-dt / cfg_.slip_tau_s);
    slip_[i] = b * slip_[i] + std::sqrt(1 - b * b) * cfg_.slip_std * gauss_(rng_);
  }
  const double sl = cfg_.wheel_radius[0] * omega_[0] * (1.0 + slip_[0]);
  const double sr = cfg_.wheel_radius[1] * omega_[1] * (1.0 + slip_[1]);
  double v = 0.5 * (sl + sr);
  double w = (sr - sl) / cfg_.track * (1.0 - cfg_.turn_scrub);

  const double mid = pose_.theta + 0.5 * w * dt;
  const double nx = pose_.x + v * dt * std::cos(mid), ny = pose_.y + v * dt * std::sin(mid);
  const bool hit = collides(nx, ny);
  if (hit) {
    if (!in_contact_) ++collisions_;
    v = 0.0;  // the wall stops translation; the robot can still turn in place
  } else {
    pose_.x = nx;
    pose_.y = ny;
  }
  in_contact_ = hit;
  pose_.theta = wrap_angle(pose_.theta + w * dt);
  ground_v_ = v;
  ground_w_ = w;

  // IMU accumulation (averaged over the read interval, as a sensor's DLPF would).
  bias_ += cfg_.gyro_bias_walk * std::sqrt(dt) * gauss_(rng_);
  gyro_sample_sum_ += w * cfg_.gyro_scale + bias_;
  true_w_sum_ += w;
  accel_sum_[0] += (v - prev_v_) / dt;
  accel_sum_[1] += v * w;
  prev_v_ = v;
  ++gyro_samples_;
  yaw_ = wrap_angle(yaw_ + (w + bias_) * dt);

  now_us_ += step_us_;

  // Lidar: each beam at its own time from the pose at that time. RPLidar spins clockwise, so
  // thetas decrease through a scan and the world ray angle is pose.theta - theta.
  while (next_beam_us_ <= now_us_) {
    if (beam_index_ == 0) {
      building_ = LaserScan{};
      building_.utime = next_beam_us_;
    }
    const double theta = 2.0 * kPi * (1.0 - (beam_index_ + 0.5) / cfg_.lidar_beams);
    const double ang = pose_.theta - theta;
    const double ox = pose_.x + cfg_.lidar_mount_x * std::cos(pose_.theta);
    const double oy = pose_.y + cfg_.lidar_mount_x * std::sin(pose_.theta);
    double r = raycast(ox, oy, ang, cfg_.lidar_max_range);
    const bool dropped = uni_(rng_) < cfg_.lidar_dropout;
    r += cfg_.lidar_range_noise * gauss_(rng_);
    if (!dropped && r >= cfg_.lidar_min_range && r < cfg_.lidar_max_range) {
      building_.ranges.push_back(static_cast<float>(r));
      building_.thetas.push_back(static_cast<float>(theta));
      building_.times.push_back(next_beam_us_);
      building_.intensities.push_back(47.0f);
    }
    next_beam_us_ += beam_period_us_;
    if (++beam_index_ >= cfg_.lidar_beams) {
      beam_index_ = 0;
      ready_ = std::move(building_);
      next_beam_us_ = ready_->utime + scan_period_us_;
    }
  }
}

void Simulator::advance_to(int64_t utime) {
  while (now_us_ + step_us_ <= utime) step();
}

ImuReading Simulator::imu() {
  ImuReading r;
  r.utime = now_us_;
  const int n = std::max(1, gyro_samples_);
  const double rate = 1.0 / (cfg_.physics_dt_s * n);  // read rate
  const double gyro_sigma = cfg_.gyro_noise_density * std::sqrt(rate / 2.0);
  r.gyro[2] = static_cast<float>(gyro_sample_sum_ / n + gyro_sigma * gauss_(rng_));
  r.gyro[0] = static_cast<float>(gyro_sigma * gauss_(rng_));
  r.gyro[1] = static_cast<float>(gyro_sigma * gauss_(rng_));
  r.accel[0] = static_cast<float>(accel_sum_[0] / n + cfg_.accel_noise * gauss_(rng_));
  r.accel[1] = static_cast<float>(accel_sum_[1] / n + cfg_.accel_noise * gauss_(rng_));
  r.accel[2] = static_cast<float>(9.81 + cfg_.accel_noise * gauss_(rng_));
  r.yaw = static_cast<float>(yaw_);
  gyro_sample_sum_ = 0.0;
  true_w_sum_ = 0.0;
  accel_sum_[0] = accel_sum_[1] = 0.0;
  gyro_samples_ = 0;
  return r;
}

std::optional<LaserScan> Simulator::take_scan() {
  auto out = std::move(ready_);
  ready_.reset();
  return out;
}

}  // namespace mbot::sim
