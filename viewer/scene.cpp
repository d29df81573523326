#include "viewer/scene.hpp"

#include <algorithm>
#include <cmath>

namespace mbot::viewer {

void ChannelMonitor::on_message(const std::string& channel, const std::string& type, size_t bytes,
                                int64_t now_us) {
  auto& s = stats_[channel];
  if (!type.empty()) s.type = type;
  if (s.count > 0 && now_us >= s.last_us) {
    const double dt = static_cast<double>(now_us - s.last_us) * 1e-6;
    s.period_s = s.period_s == 0 ? dt : 0.9 * s.period_s + 0.1 * dt;
  }
  ++s.count;
  s.bytes += static_cast<int64_t>(bytes);
  s.last_us = now_us;
  s.recent.push_back(now_us);
}

nlohmann::json ChannelMonitor::snapshot(int64_t now_us) {
  auto out = nlohmann::json::array();
  const auto window_us = static_cast<int64_t>(window_s * 1e6);
  for (auto& [name, s] : stats_) {
    while (!s.recent.empty() && s.recent.front() < now_us - window_us) s.recent.pop_front();
    const double age = std::max(0.0, static_cast<double>(now_us - s.last_us) * 1e-6);
    const double silent_after = std::max(silent_periods * s.period_s, min_silent_s);
    out.push_back({{"name", name},
                   {"type", s.type},
                   {"count", s.count},
                   {"bytes", s.bytes},
                   {"rate_hz", static_cast<double>(s.recent.size()) / window_s},
                   {"age_s", age},
                   {"silent", age > silent_after}});
  }
  return out;
}

namespace {
nlohmann::json map_message(const OccupancyGrid& g, int64_t utime, bool full) {
  return {{"type", "map"},
          {"full", full},
          {"width", g.width},
          {"height", g.height},
          {"origin", {g.origin_x, g.origin_y}},
          {"resolution", g.resolution},
          {"utime", utime},
          {"runs", nlohmann::json::array()}};
}
nlohmann::json run(const std::vector<int8_t>& cells, size_t first, size_t end) {
  return {first, base64(reinterpret_cast<const uint8_t*>(cells.data()) + first, end - first)};
}
}  // namespace

nlohmann::json MapChanges::full(int64_t utime) const {
  if (sent_.cells.empty()) return nullptr;
  auto m = map_message(sent_, utime, true);
  m["runs"].push_back(run(sent_.cells, 0, sent_.cells.size()));
  return m;
}

nlohmann::json MapChanges::update(const OccupancyGrid& g, int64_t utime) {
  const bool same_frame = g.width == sent_.width && g.height == sent_.height &&
                          g.origin_x == sent_.origin_x && g.origin_y == sent_.origin_y &&
                          g.resolution == sent_.resolution && g.cells.size() == sent_.cells.size();
  if (!same_frame || sent_.cells.empty()) {
    sent_ = g;
    return full(utime);
  }
  auto m = map_message(g, utime, false);
  const size_t n = g.cells.size(), gap = static_cast<size_t>(std::max(1, merge_gap));
  size_t i = 0;
  while (i < n) {
    if (g.cells[i] == sent_.cells[i]) {
      ++i;
      continue;
    }
    size_t end = i + 1, same = 0;
    for (size_t j = i + 1; j < n && same < gap; ++j) {
      if (g.cells[j] != sent_.cells[j])
        end = j + 1, same = 0;
      else
        ++same;
    }
    m["runs"].push_back(run(g.cells, i, end));
    std::copy(g.cells.begin() + static_cast<std::ptrdiff_t>(i),
              g.cells.begin() + static_cast<std::ptrdiff_t>(end),
              sent_.cells.begin() + static_cast<std::ptrdiff_t>(i));
    i = end;
  }
  if (m["runs"].empty()) return nullptr;
  return m;
}

void TruthFrame::on_status(int mode, int64_t scans) {
  const bool restarted = !status_seen_ || mode != mode_ || scans < scans_;
  scans_ = scans;
  if (!restarted) return;
  const bool first = !status_seen_;
  status_seen_ = true, mode_ = mode;
  if (mode == kFull) {
    known_ = false;  // found at the next pose
  } else if (mode == kMapping || first || request_map_file_) {
    known_ = true, world_to_slam_ = {};
  }  // localization in the map built so far: its frame stays
  request_map_file_ = false;
}

void TruthFrame::on_slam_pose(const Pose2& slam, const std::optional<Pose2>& truth) {
  if (known_ || !status_seen_ || mode_ != kFull || !truth) return;
  world_to_slam_ = compose(slam, inverse(*truth));
  known_ = true;
}

void TruthAligner::add(const TimedPose& truth) {
  if (!recent_.empty() && truth.utime < recent_.back().utime) recent_.clear();  // time went back
  recent_.push_back(truth);
  const auto keep_us = static_cast<int64_t>(keep_s * 1e6);
  while (recent_.size() > 1 && recent_.front().utime < truth.utime - keep_us) recent_.pop_front();
}

std::optional<Pose2> TruthAligner::at(int64_t utime) const {
  const TimedPose* best = nullptr;
  for (const auto& p : recent_)
    if (!best || std::llabs(p.utime - utime) < std::llabs(best->utime - utime)) best = &p;
  if (!best || std::llabs(best->utime - utime) > 50'000) return std::nullopt;
  return best->pose;
}

int64_t PlaybackClock::advance(double wall_s) {
  if (!playing_ || !(wall_s > 0)) return at_;
  at_ = std::min(last_, at_ + static_cast<int64_t>(wall_s * speed_ * 1e6));
  if (at_ >= last_) playing_ = false;
  return at_;
}

void PlaybackClock::play() {
  if (at_ >= last_) at_ = first_;
  playing_ = true;
}

bool PlaybackClock::seek(int64_t t_us) {
  const int64_t to = std::clamp(t_us, first_, last_);
  const bool back = to < at_;
  at_ = to;
  return back;
}

void PlaybackClock::set_speed(double s) {
  if (std::isfinite(s)) speed_ = std::clamp(s, 0.05, 50.0);
}

nlohmann::json PlaybackClock::state() const {
  return {{"type", "playback"},
          {"t_s", static_cast<double>(at_ - first_) * 1e-6},
          {"duration_s", static_cast<double>(last_ - first_) * 1e-6},
          {"playing", playing_},
          {"speed", speed_}};
}

}  // namespace mbot::viewer
