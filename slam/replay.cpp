// Offline replay (see replay.hpp).
#include "slam/replay.hpp"

#include <fmt/format.h>

#include <deque>
#include <stdexcept>

#include "common/trajectory.hpp"

namespace mbot::slam {

BeamTimes parse_beam_times(const std::string& s) {
  if (s == "log") return BeamTimes::kLog;
  if (s == "auto") return BeamTimes::kAuto;
  if (s == "start") return BeamTimes::kStart;
  if (s == "end") return BeamTimes::kEnd;
  throw std::invalid_argument("beam times: log, auto, start or end, not '" + s + "'");
}

void BeamTimer::apply(LaserScan& sc) {
  const int64_t period = last_utime_ > 0 ? sc.utime - last_utime_ : 0;
  last_utime_ = sc.utime;
  if (mode_ == BeamTimes::kLog || period <= 0 || period >= 1'000'000 || sc.ranges.empty()) return;
  const bool tiny = sc.times.size() < 2 || (sc.times.back() - sc.times.front()) < period / 10;
  if (mode_ == BeamTimes::kAuto && !tiny) return;
  spread_beam_times(sc, period, mode_ != BeamTimes::kStart);
}

SensorLog from_carmen(const CarmenLog& c) {
  SensorLog log;
  log.odometry_per_scan = true;
  for (const auto& s : c.scans) {
    log.events.emplace_back(TimedPose{s.scan.utime, s.odom});
    log.events.emplace_back(s.scan);
    log.trajectory_stamps.push_back(fmt::format("{:.6f}", s.timestamp));
  }
  log.bad_messages = c.bad_lines;
  return log;
}

void smooth_with_graph(std::vector<TimedPose>& trajectory, const std::vector<bool>& processed,
                       const GraphBackend& graph) {
  const auto nodes = graph.trajectory();
  int k = -1;
  Pose2 online, optimized;  // the last node's pose as reported then, and as optimized
  for (size_t i = 0; i < trajectory.size(); ++i) {
    Pose2& p = trajectory[i].pose;
    if (processed[i] && k + 1 < static_cast<int>(nodes.size())) {
      ++k;
      online = p;
      optimized = p = nodes[size_t(k)].pose;
    } else if (k >= 0) {
      p = compose(optimized, relative(online, p));
    }
  }
}

ReplayResult replay(Slam& slam, const SensorLog& log, BeamTimes beam_times,
                    const std::function<void(double)>& progress) {
  ReplayResult r;
  std::vector<bool> processed;
  BeamTimer timer(beam_times);
  const bool mapping = slam.options().mode == Mode::kMapping;
  auto handle = [&](const LaserScan& s) {
    std::optional<Pose2> given;
    if (mapping && !log.odometry_per_scan) {
      const int64_t tref = s.times.empty() ? s.utime : s.times.back();
      Pose2 tp;
      if (!pose_at(log.truth, tref + log.clock_offset, tp, 300'000)) return;
      given = tp;
    }
    const auto u = slam.add_scan(s, given);
    r.trajectory.push_back({u.utime, u.pose});
    processed.push_back(u.processed);
  };
  std::deque<LaserScan> pending;
  const size_t n = log.events.size();
  for (size_t i = 0; i < n; ++i) {
    if (const auto* o = std::get_if<TimedPose>(&log.events[i])) {
      slam.add_odometry(o->utime, o->pose);
    } else {
      LaserScan s = std::get<LaserScan>(log.events[i]);
      if (log.odometry_per_scan) {
        handle(s);
      } else {
        timer.apply(s);
        pending.push_back(std::move(s));
      }
    }
    while (!pending.empty() && slam.odometry_covers(pending.front())) {
      handle(pending.front());
      pending.pop_front();
    }
    if (progress && (i % 200 == 0)) progress(static_cast<double>(i + 1) / n);
  }
  for (const auto& s : pending) handle(s);
  if (slam.finish_graph()) smooth_with_graph(r.trajectory, processed, *slam.graph());
  for (size_t i = 0; i < r.trajectory.size(); ++i) {
    const auto& [utime, p] = r.trajectory[i];
    const std::string t =
        i < log.trajectory_stamps.size() ? log.trajectory_stamps[i] : std::to_string(utime);
    r.lines.push_back(fmt::format("{} {:.6f} {:.6f} {:.6f}", t, p.x, p.y, p.theta));
  }
  if (progress) progress(1.0);
  return r;
}

}  // namespace mbot::slam
