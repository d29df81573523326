// How fast the robot stops when its commands stop (a killed controller or firmware), measured
// from the simulator's truth: for each gap of at least min_gap_s in a command stream, the time
// from its last command to the first true pose from which the robot stands still.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/geometry.hpp"

namespace mbot {

struct StopLatencyOptions {
  double min_gap_s = 0.6;     ///< a shorter silence is not a command stop (watchdog + braking)
  double still_speed = 0.01;  ///< m/s: below this (and still_turn) the robot stands
  double still_turn = 0.05;   ///< rad/s
};

struct CommandGap {
  std::string channel;
  double last_command_s = 0;  ///< truth time of the last command before the gap
  double gap_s = 0;           ///< until commands came again (or the end)
  /// From the last command to standing still; nullopt: still moving when the gap ended.
  std::optional<double> stop_latency_s;
};

class StopLatency {
 public:
  explicit StopLatency(StopLatencyOptions o = {}) : o_(o) {}
  /// A command on a watched stream arrived (stamped with the latest truth time).
  void on_command(const std::string& channel);
  /// The true pose at utime (the simulator's clock).
  void on_truth(int64_t utime, const Pose2& p);
  /// The gaps so far (a gap still open at the end is included, up to the last truth).
  std::vector<CommandGap> gaps() const;
  /// The largest stop latency of the gaps (a gap without a stop: its length); nullopt: no gap.
  std::optional<double> worst_s() const;

 private:
  struct Stream {
    std::string channel;
    double last = -1;                   ///< truth time of its last command (-1: none yet)
    std::optional<double> still_since;  ///< in the current silence: stood still from
  };
  Stream& stream(const std::string& channel);
  /// The stream's silence up to `until` as a gap, when it is long enough.
  std::optional<CommandGap> gap_of(const Stream& s, double until) const;
  StopLatencyOptions o_;
  std::vector<Stream> streams_;
  std::vector<CommandGap> gaps_;
  std::optional<Pose2> last_pose_;
  double now_ = -1;
};

/// The gaps as report.json says them (the one conversion): [{channel, last_command_s, gap_s,
/// stop_latency_s (null: still moving when the gap ended)}].
nlohmann::json command_gaps_json(const std::vector<CommandGap>& gaps);

}  // namespace mbot
