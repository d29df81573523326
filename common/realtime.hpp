// Real-time scheduling for the loops that stand for hardware timing (the wheel loop on the host,
// the simulated board): SCHED_FIFO at a priority and the process's memory locked, where the
// system allows it (root, or an rtprio limit); otherwise the reason, and nothing changes. And the
// periodic timer such a loop runs on (absolute deadlines, so that late wake-ups do not add up).
#pragma once

#include <cstdint>
#include <string>

namespace mbot {

/// priority 1..99; 0 does nothing and returns "". Returns "" on success, else why not.
std::string set_realtime_priority(int priority);

/// A periodic timer on CLOCK_MONOTONIC (Linux timerfd) that a poll() loop waits on with its
/// other descriptors: the kernel keeps the deadlines, first + k * period, however late the
/// process wakes.
class PeriodicTimer {
 public:
  PeriodicTimer();  ///< disarmed; throws std::runtime_error when the system refuses a timer
  ~PeriodicTimer();
  PeriodicTimer(const PeriodicTimer&) = delete;
  PeriodicTimer& operator=(const PeriodicTimer&) = delete;
  /// The first deadline first_s from now, then every period_s.
  void arm(double first_s, double period_s);
  void disarm();
  bool armed() const { return armed_; }
  int fd() const { return fd_; }
  /// Deadlines passed since the last call (0: none; > 1: the loop missed some). Never blocks.
  uint64_t expirations();

 private:
  int fd_ = -1;
  bool armed_ = false;
};

}  // namespace mbot
