// The square demo's logic and report (see square_demo.hpp).
#include "motion_controller/square_demo.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common/json_text.hpp"
#include "common/plot.hpp"

namespace mbot::control {

SquareDemo::SquareDemo(int loops, double size)
    : loops_(loops),
      size_(size),
      source_(FollowerOptions{}.stale_timeout_s, FollowerOptions{}.stale_timeout_s) {
  for (int i = 0; i < loops; ++i) {
    path_.push_back({size, 0, kPi / 2});
    path_.push_back({size, size, kPi});
    path_.push_back({0, size, -kPi / 2});
    path_.push_back({0, 0, 0});
  }
  poly_ = {{0, 0, 0}};
  for (int i = 0; i < 4; ++i) poly_.push_back(path_[i]);
}

void SquareDemo::on_truth(const TimedPose& t) {
  if (t.utime == last_truth_utime_) return;  // a resent tick's: one sample per tick
  last_truth_utime_ = t.utime;
  const Pose2& p = t.pose;
  if (!have_start_) start_ = p, have_start_ = true;
  const Pose2 r = relative(start_, p);
  if (done_) return;
  truth_last_ = r;
  if (t_first_ >= 0) {
    tx_.push_back(r.x), ty_.push_back(r.y);
    track_err_.push_back(distance_to_path(poly_, r.x, r.y));
  }
}

void SquareDemo::on_odometry(const TimedPose& p) {
  if (done_ || p.utime == last_odom_utime_) return;  // a resent tick's
  last_odom_utime_ = p.utime;
  odom_last_ = p.pose;
  source_.on_odometry(odom_last_, p.utime);
  if (t_first_ >= 0) ox_.push_back(p.pose.x), oy_.push_back(p.pose.y);
}

void SquareDemo::on_motor_command(int64_t utime, double v, double w) {
  if (std::abs(v) > 1e-4 || std::abs(w) > 1e-4) {
    moving_ = true;
    last_motion_ = utime;
  }
}

bool SquareDemo::on_path_confirmed() {
  const bool first = !got_ack_;
  got_ack_ = true;
  return first;
}

bool SquareDemo::on_tick(int64_t utime) {
  // A repeated tick (lockstep start-up, or the simulator resending a tick a participant is slow
  // to acknowledge) is judged once: judged again, with the odometry that came in between, the
  // end fell a tick earlier when the machine was loaded.
  if (utime <= now_ && now_ > 0) return false;
  bool send = false;
  now_ = utime;
  // 2 s at rest first (gyro bias), then the path; resent each second until confirmed.
  if (!got_ack_ && now_ - last_send_ >= 1'000'000 && now_ >= 2'000'000) {
    send = true;
    last_send_ = now_;
    if (t_first_ < 0) t_first_ = now_;  // the mission clock starts when the path first goes out
  }
  Pose2 ctrl_pose = odom_last_;  // the pose the controller steers by (SLAM-corrected when present)
  source_.pose(now_, ctrl_pose);
  if (!done_ && t_first_ >= 0 && moving_ && now_ - last_motion_ > 1'000'000 &&
      (distance(odom_last_, path_.back()) < 0.05 || distance(ctrl_pose, path_.back()) < 0.05))
    done_ = true;
  return send;
}

void SquareDemo::write(const std::string& dir, const sim::World& world) const {
  std::filesystem::create_directories(dir);
  double se = 0;
  for (double e : track_err_) se += e * e;
  const double rms = track_err_.empty() ? 0 : std::sqrt(se / track_err_.size());
  const double final_err = distance(odom_last_, truth_last_);
  const double home_err = std::hypot(truth_last_.x, truth_last_.y);
  const nlohmann::json rep = {
      {"completed", done_},        {"loops", loops_},           {"square_m", size_},
      {"duration_s", elapsed_s()}, {"tracking_rms_m", rms},     {"odometry_final_err_m", final_err},
      {"home_err_m", home_err},    {"collisions", collisions_}, {"world", world.name}};
  std::ofstream(dir + "/report.json") << json_text(rep) << "\n";
  Plot p(fmt::format("demo: {} x {:.1f} m square in '{}' (start frame)", loops_, size_, world.name),
         "x [m]", "y [m]");
  // world map in the start frame is only axis-aligned when start theta = 0; draw it shifted
  OccupancyGrid g = world.map;
  g.origin_x -= start_.x;
  g.origin_y -= start_.y;
  if (std::abs(start_.theta) < 1e-6) p.background(g);
  p.set_xrange(-1.2, size_ + 1.2);
  p.set_yrange(-1.2, size_ + 1.2);
  std::vector<double> px, py;
  for (const auto& q : poly_) px.push_back(q.x), py.push_back(q.y);
  p.add_line(px, py, colors::kGray, "target", true);
  p.add_line(tx_, ty_, colors::kBlack, "true (TRUE_POSE)");
  p.add_line(ox_, oy_, colors::kBlue, "estimated (ODOMETRY)");
  p.save(dir + "/path.png", 800, 800);
  fmt::print(
      "demo: {}: tracking RMS {:.3f} m, odometry error at end {:.3f} m, home error {:.3f} m, "
      "{} collisions\n      wrote {}/path.png and {}/report.json\n",
      done_ ? "square completed" : "NOT completed", rms, final_err, home_err, collisions_, dir,
      dir);
}

}  // namespace mbot::control
