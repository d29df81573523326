// ODOMETRY on the host's clock, for a process that pairs it with what the host stamps (scans,
// camera frames, SLAM poses): the board's stamps go through common/clock_offset.hpp against the
// host's clock, which a process knows from MBOT_TIMESYNC (the simulator's tick; on the robot
// board_link's host clock).
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "common/bus_lcm.hpp"
#include "common/clock_offset.hpp"
#include "common/time_guard.hpp"

namespace mbot {

/// The host's clock as the bus says it: the last MBOT_TIMESYNC (the simulator's tick; on the
/// robot board_link's host clock), carried forward on the steady clock (in lockstep: the tick
/// itself). A stray stamp does not move it (common/time_guard.hpp).
class HostClock {
 public:
  HostClock(Bus& bus, const std::string& timesync, bool lockstep);
  HostClock(const HostClock&) = delete;  // its subscription holds `this`
  HostClock& operator=(const HostClock&) = delete;
  /// Nothing before the first timesync.
  std::optional<int64_t> now_us() const;

 private:
  TimeGuard guard_;
  bool lockstep_;
  std::optional<int64_t> sync_utime_;
  std::chrono::steady_clock::time_point sync_at_;
};

class OdometryClock {
 public:
  /// timesync: the MBOT_TIMESYNC channel; lockstep: the host's clock is the tick itself (in real
  /// time it is carried forward on the steady clock from the last timesync: they come at 10 Hz
  /// on the robot); who: the process, for its log.
  OdometryClock(Bus& bus, const std::string& timesync, bool lockstep, std::string who,
                ClockOffsetOptions o = {});

  /// An ODOMETRY stamp on the host's clock (its arrival is a sample when the host's clock is
  /// known); call once per message, in order.
  int64_t to_host(int64_t odometry_utime);

 private:
  HostClock host_;
  ClockOffset offset_;
  std::string who_;
  int64_t told_us_ = 0;
};

}  // namespace mbot
