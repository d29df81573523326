// The slam process's logic (see slam_node.hpp).
#include "slam/slam_node.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <stdexcept>

namespace mbot::slam {

SlamNode::SlamNode(const SlamOptions& o, std::optional<OccupancyGrid> fixed_map)
    : o_(o), fixed_(std::move(fixed_map)) {
  if (o_.mode == Mode::kLocalization && !fixed_)
    throw std::invalid_argument("--mode localization needs --map");
  slam_ = make(o_.mode);
}

std::unique_ptr<Slam> SlamNode::make(Mode m) const {
  SlamOptions so = o_;
  so.mode = m;
  if (fixed_) so.fit_map_to(*fixed_);
  auto s = std::make_unique<Slam>(so);
  if (fixed_ && m == Mode::kLocalization) s->set_map(*fixed_);
  return s;
}

void SlamNode::resume_from(SlamCheckpoint c, double max_age_s) {
  resume_ = std::move(c);
  resume_max_age_s_ = max_age_s;
}

std::string SlamNode::resume_from_file(const std::string& path) {
  if (path.empty() || !std::filesystem::exists(path)) return {};
  try {
    resume_from(read_checkpoint(path));
  } catch (const std::runtime_error& e) {
    return std::string(e.what()) + ": starting afresh";
  }
  return {};
}

std::string SlamNode::save_checkpoint(const std::string& path) const {
  if (path.empty()) return {};
  try {
    write_checkpoint(checkpoint(), path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return {};
}

bool SlamNode::take_mode_of(const SlamCheckpoint& c) {
  // a slam restarted mid-task starts in its profile's mode; the checkpoint says which one the
  // task had put it in (in localization its map is the given map)
  try {  // kKeep: the start (and global_localization) stays the profile's; resume sets the pose
    switch_mode(c.mode, c.mode == Mode::kLocalization ? std::optional(c.map) : std::nullopt,
                Start::kKeep, {});
  } catch (const std::invalid_argument&) {
    return false;
  }
  return true;
}

SlamCheckpoint SlamNode::checkpoint() const {
  const auto st = slam_->state();
  // the odometry as the board sends it (a restarted slam continues from the raw stream)
  return {o_.mode,     st.utime, st.pose, odometry_.to_raw(st.odom), st.processed, st.averages,
          *st.map, *st.frozen};
}

void SlamNode::on_odometry(const TimedPose& p) {
  if (resume_) {
    const SlamCheckpoint c = std::move(*resume_);
    resume_.reset();
    const double age = (p.utime - c.utime) * 1e-6;
    const Mode was = o_.mode;
    if (age < 0 || age > resume_max_age_s_)
      note_ = fmt::format(
          "checkpoint taken at t={:.1f} s, the clock is at {:.1f} s: another run's, starting "
          "afresh",
          c.utime * 1e-6, p.utime * 1e-6);
    else if (c.mode != o_.mode && !take_mode_of(c))
      note_ = fmt::format("checkpoint of {} mode, which this slam cannot take: starting afresh",
                          mode_name(c.mode));
    else
      try {
        slam_->resume(c.pose, c.odom, c.processed, c.map, c.frozen, c.averages);
        last_map_ = c.utime;
        note_ = fmt::format(
            "resumed from the checkpoint of t={:.1f} s ({:.1f} s old): pose ({:.2f}, {:.2f}, "
            "{:.2f}), {} scans processed before{}",
            c.utime * 1e-6, age, c.pose.x, c.pose.y, c.pose.theta, c.processed,
            was == c.mode ? "" : fmt::format("; in its {} mode (started in {})",
                                             mode_name(c.mode), mode_name(was)));
      } catch (const std::invalid_argument& e) {
        note_ = fmt::format("checkpoint refused ({}): starting afresh", e.what());
      }
  }
  const int restarts = odometry_.restarts();
  const Pose2 pose = odometry_.on_odometry(p.utime, p.pose);
  if (odometry_.restarts() > restarts)
    note_ = fmt::format(
        "odometry started again at t={:.2f} s (restarted firmware, a reset board): continued "
        "from the last pose",
        p.utime * 1e-6);
  slam_->add_odometry(p.utime, pose);
  process();
}

void SlamNode::on_scan(LaserScan s) {
  pending_.push_back(std::move(s));
  process();
}

void SlamNode::on_truth(const TimedPose& p) {
  if (o_.mode != Mode::kMapping) return;
  truth_.push_back(p);
  while (truth_.size() > 100) truth_.pop_front();
}

void SlamNode::switch_mode(Mode m, std::optional<OccupancyGrid> map, Start start,
                           const Pose2& pose) {
  if (start == Start::kGlobal && m != Mode::kLocalization)
    throw std::invalid_argument("a global start needs localization mode");
  // all or nothing: a refused switch leaves the node as it was
  const auto old_fixed = fixed_;
  const SlamOptions old_o = o_;
  if (start == Start::kAtPose) o_.initial_pose = pose, o_.global_localization = false;
  if (start == Start::kGlobal) o_.global_localization = true;
  if (map) fixed_ = std::move(map);
  if (m == Mode::kLocalization && !fixed_) {
    if (slam_->map().cells.empty()) {
      o_ = old_o;
      throw std::invalid_argument("no map to localize in");
    }
    fixed_ = slam_->map();  // localize in the map built so far
  }
  o_.mode = m;
  try {
    slam_ = make(m);
  } catch (...) {
    fixed_ = old_fixed;
    o_ = old_o;
    throw;
  }
}

void SlamNode::process() {
  while (!pending_.empty() && slam_->odometry_covers(pending_.front())) {
    const LaserScan s = std::move(pending_.front());
    pending_.pop_front();
    std::optional<Pose2> given;
    if (o_.mode == Mode::kMapping && !truth_.empty()) given = truth_.back().pose;
    const auto u = slam_->add_scan(s, given);
    const bool map = u.utime - last_map_ >= 1'000'000;
    if (map) last_map_ = u.utime;
    out_.push_back({u, u.processed && o_.mode != Mode::kMapping, map});
  }
  while (pending_.size() > 20) pending_.pop_front();  // odometry stopped: do not grow forever
}

SlamStatus SlamNode::status(const SlamUpdate& u) const {
  return {u.utime,
          o_.mode,
          o_.mode == Mode::kLocalization && o_.global_localization,
          slam_->scans_processed(),
          slam_->filter().core_spread(u.pose),
          u.fit};
}

std::vector<NodeOutput> SlamNode::take_outputs() {
  std::vector<NodeOutput> o;
  o.swap(out_);
  return o;
}

}  // namespace mbot::slam
