// In-process simulated robot (see sim_robot.hpp).
#include "evals/sim_robot.hpp"

#include <cmath>

namespace mbot::evals {

SimRobot::SimRobot(sim::World world, const SimRobotConfig& cfg)
    : cfg_(cfg),
      sim_(std::move(world), cfg.sim, cfg.seed),
      fw_(cfg.fw),
      follower_(cfg.ctrl),
      source_(cfg.ctrl.stale_timeout_s, cfg.ctrl.stale_timeout_s),
      guard_(cfg.ctrl.guard),
      tick_us_(static_cast<int64_t>(std::llround(1e6 / cfg.sim.control_hz))) {
  start_ = sim_.true_pose();
  if (cfg.slam) {
    slam::SlamOptions o = *cfg.slam;
    o.seed = cfg.seed;
    slam_ = std::make_unique<slam::Slam>(o);
  }
}

Pose2 SimRobot::true_in_start_frame() const { return relative(start_, sim_.true_pose()); }

fw::FirmwareInputs SimRobot::inputs() {
  fw::FirmwareInputs in;
  in.now_us = sim_.now_us();
  in.ticks[0] = sim_.ticks(0);
  in.ticks[1] = sim_.ticks(1);
  const auto imu = sim_.imu();
  in.imu.gyro_z = imu.gyro[2];
  in.imu.accel_x = imu.accel[0];
  in.imu.accel_y = imu.accel[1];
  in.imu.valid = true;
  return in;
}

void SimRobot::sense() {
  const int64_t now = sim_.now_us();
  out_ = fw_.step(inputs());
  const auto& op = fw_.odometry().pose();
  const Pose2 odom{op.x, op.y, op.theta};
  if (slam_) slam_->add_odometry(now, odom);
  source_.on_odometry(odom, now);
  guard_.on_odometry(now, odom);
}

std::optional<slam::SlamUpdate> SimRobot::act(const control::Command& c) {
  const int64_t now = sim_.now_us();
  fw_.set_command(static_cast<float>(c.v), static_cast<float>(c.w), now);
  sim_.set_pwm(out_.pwm[0], out_.pwm[1]);
  // A scan finished during the previous tick is processed once the odometry covers its last beam
  // (sense() has just added this tick's), as the slam process waits for it: without that, its
  // last beams and its reference pose would take the odometry of before they were measured.
  std::optional<slam::SlamUpdate> u;
  if (pending_ && slam_) u = process_pending();
  sim_.advance_to(now + tick_us_);
  auto scan = sim_.take_scan();
  if (scan) guard_.on_scan(*scan);
  if (scan && slam_) pending_ = std::move(scan);
  return u;
}

slam::SlamUpdate SimRobot::process_pending() {
  const auto u = slam_->add_scan(*pending_);
  pending_.reset();
  source_.on_slam(u.pose, u.utime);
  return u;
}

Sample SimRobot::tick(double v, double w) {
  const int64_t now = sim_.now_us();
  fw_.set_command(static_cast<float>(v), static_cast<float>(w), now);
  const auto out = fw_.step(inputs());
  sim_.set_pwm(out.pwm[0], out.pwm[1]);
  sim_.advance_to(now + tick_us_);
  (void)sim_.take_scan();
  Sample s;
  s.t = static_cast<double>(sim_.now_us()) * 1e-6;
  s.truth = true_in_start_frame();
  const auto& e = fw_.odometry().encoder_pose();
  const auto& f = fw_.odometry().fused_pose();
  s.encoder = {e.x, e.y, e.theta};
  s.fused = {f.x, f.y, f.theta};
  s.v_cmd = v;
  s.w_cmd = w;
  s.v_true = sim_.wheel_v();
  s.w_true = sim_.wheel_w();
  s.v_ground = sim_.ground_v();
  s.w_ground = sim_.ground_w();
  s.pwm[0] = out.pwm[0];
  s.pwm[1] = out.pwm[1];
  return s;
}

Sample SimRobot::tick_command(double v, double w) { return tick(v, w); }

std::vector<Sample> SimRobot::follow(const std::vector<Pose2>& path, double timeout_s) {
  follower_.set_path(path);
  std::vector<Sample> out;
  const double t_end = time_s() + timeout_s;
  // Let the firmware see the first command before moving (and the gyro bias settle at rest).
  while (time_s() < t_end) {
    const auto& f = fw_.odometry().pose();
    const control::Command c = follower_.update({f.x, f.y, f.theta});
    out.push_back(tick(c.v, c.w));
    if (follower_.done()) break;
  }
  return out;
}

OdomErrors odometry_errors(const std::vector<Sample>& s, bool fused) {
  OdomErrors e;
  if (s.empty()) return e;
  double sp = 0, sh = 0;
  for (const auto& x : s) {
    const Pose2& o = fused ? x.fused : x.encoder;
    sp += distance(o, x.truth);
    sh += std::abs(angle_diff(o.theta, x.truth.theta));
  }
  e.mean_pos_err_m = sp / s.size();
  e.mean_heading_err_deg = sh / s.size() * 180.0 / kPi;
  const Pose2& o = fused ? s.back().fused : s.back().encoder;
  e.final_pos_err_m = distance(o, s.back().truth);
  return e;
}

StepMetrics step_metrics(const std::vector<double>& t, const std::vector<double>& y, double t0,
                         double target) {
  StepMetrics m;
  const double a = std::abs(target), sgn = target >= 0 ? 1.0 : -1.0;
  double t10 = -1, t90 = -1, peak = 0, last_out = t0;
  for (size_t i = 0; i < t.size(); ++i) {
    if (t[i] < t0) continue;
    const double v = sgn * y[i];
    if (t10 < 0 && v >= 0.1 * a) t10 = t[i];
    if (t90 < 0 && v >= 0.9 * a) t90 = t[i];
    peak = std::max(peak, v);
    if (std::abs(v - a) > 0.01 * a) last_out = t[i];
  }
  m.rise_s = (t10 >= 0 && t90 >= 0) ? t90 - t10 : INFINITY;
  m.overshoot_pct = a > 0 ? std::max(0.0, (peak - a) / a * 100.0) : 0.0;
  m.settle_1pct_s = last_out - t0;
  return m;
}

}  // namespace mbot::evals
