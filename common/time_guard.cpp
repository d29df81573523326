// A clock that one bad timestamp cannot move (see time_guard.hpp).
#include "common/time_guard.hpp"

namespace mbot {

namespace {
bool near(int64_t a, int64_t b, int64_t limit) {
  // |a - b| <= limit without overflow for any int64 pair.
  return a >= b
             ? static_cast<uint64_t>(a) - static_cast<uint64_t>(b) <= static_cast<uint64_t>(limit)
             : static_cast<uint64_t>(b) - static_cast<uint64_t>(a) <= static_cast<uint64_t>(limit);
}
}  // namespace

bool TimeGuard::accept(int64_t utime) {
  if (!started_ || near(utime, last_, o_.max_jump_us)) {
    started_ = true;
    last_ = utime;
    agreeing_ = 0;
    return true;
  }
  ++refused_;
  if (agreeing_ > 0 && near(utime, candidate_, o_.max_jump_us) && utime >= candidate_)
    ++agreeing_;
  else
    agreeing_ = 1;
  candidate_ = utime;
  if (agreeing_ < o_.confirm) return false;
  --refused_;  // it was the clock, not a bad message
  last_ = utime;
  agreeing_ = 0;
  return true;
}

}  // namespace mbot
