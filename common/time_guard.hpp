// A clock read from messages (MBOT_TIMESYNC, a message's utime) that one corrupted or stray
// message cannot move: a time more than max_jump_us away from the last accepted one is refused and
// counted, unless `confirm` refused times in a row agree with each other (a clock that really
// jumped: a restarted simulator, a board that re-synchronized). Without it one timestamp of
// 2.5e12 s ends a mission's time limit at once (found by ./mbot eval faults, corrupted bytes).
#pragma once

#include <cstdint>

namespace mbot {

struct TimeGuardOptions {
  /// Farther from the last accepted time than this: refused. A quarter second: twice a 100 Hz
  /// clock's delayed or re-stamped messages may be off (100 +- 50 ms, 0.2 s), half the
  /// controller's stale-pose limit (a stamp accepted early cannot make a fresh pose stale).
  int64_t max_jump_us = 250'000;
  int confirm = 3;  ///< refused times in a row that agree: the clock jumped
};

class TimeGuard {
 public:
  explicit TimeGuard(TimeGuardOptions o = {}) : o_(o) {}
  /// Whether utime is a time to go by (the first one always is).
  bool accept(int64_t utime);
  int64_t refused() const { return refused_; }
  int64_t last() const { return last_; }

 private:
  TimeGuardOptions o_;
  bool started_ = false;
  int64_t last_ = 0, candidate_ = 0, refused_ = 0;
  int agreeing_ = 0;
};

}  // namespace mbot
