#include "common/stop_latency.hpp"

#include <algorithm>
#include <cmath>

namespace mbot {

StopLatency::Stream& StopLatency::stream(const std::string& channel) {
  for (auto& s : streams_)
    if (s.channel == channel) return s;
  streams_.push_back({channel, -1, std::nullopt});
  return streams_.back();
}

std::optional<CommandGap> StopLatency::gap_of(const Stream& s, double until) const {
  if (s.last < 0 || until - s.last < o_.min_gap_s) return std::nullopt;
  CommandGap g{s.channel, s.last, until - s.last, std::nullopt};
  if (s.still_since) g.stop_latency_s = std::max(0.0, *s.still_since - s.last);
  return g;
}

void StopLatency::on_command(const std::string& channel) {
  Stream& s = stream(channel);
  if (now_ < 0) return;
  if (auto g = gap_of(s, now_)) gaps_.push_back(*g);
  s.last = now_;
  s.still_since.reset();
}

void StopLatency::on_truth(int64_t utime, const Pose2& p) {
  const double t = utime * 1e-6;
  if (last_pose_ && t > now_) {
    const double dt = t - now_;
    const double v = std::hypot(p.x - last_pose_->x, p.y - last_pose_->y) / dt;
    const double w = std::abs(angle_diff(p.theta, last_pose_->theta)) / dt;
    const bool still = v < o_.still_speed && w < o_.still_turn;
    // standing from the previous pose on (a robot already standing: from its last command)
    if (still)
      for (auto& s : streams_)
        if (s.last >= 0 && !s.still_since) s.still_since = std::max(s.last, now_);
    if (!still)
      for (auto& s : streams_) s.still_since.reset();  // it moved again without commands
  }
  if (!last_pose_ || t > now_) now_ = t, last_pose_ = p;
}

std::vector<CommandGap> StopLatency::gaps() const {
  auto all = gaps_;
  for (const auto& s : streams_)  // the silences still open
    if (auto g = gap_of(s, now_)) all.push_back(*g);
  return all;
}

std::optional<double> StopLatency::worst_s() const {
  std::optional<double> w;
  for (const auto& g : gaps()) {
    const double l = g.stop_latency_s.value_or(g.gap_s);
    if (!w || l > *w) w = l;
  }
  return w;
}

nlohmann::json command_gaps_json(const std::vector<CommandGap>& gaps) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& g : gaps)
    a.push_back({{"channel", g.channel},
                 {"last_command_s", g.last_command_s},
                 {"gap_s", g.gap_s},
                 {"stop_latency_s", g.stop_latency_s ? nlohmann::json(*g.stop_latency_s)
                                                     : nlohmann::json(nullptr)}});
  return a;
}

}  // namespace mbot
