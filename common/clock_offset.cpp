#include "common/clock_offset.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/median.hpp"

namespace mbot {

ClockOffset::ClockOffset(ClockOffsetOptions o) : o_(o) {}

void ClockOffset::on_arrival(int64_t sender_utime, int64_t receiver_utime) {
  // The window on the receiver's clock: a sender's stray or re-ordered stamps cannot move it.
  if (!samples_.empty() && receiver_utime < samples_.back().first)
    samples_.clear();  // the receiver's clock went back (a restarted simulation)
  samples_.emplace_back(receiver_utime, sender_utime - receiver_utime);
  const auto window_us = static_cast<int64_t>(o_.window_s * 1e6);
  while (samples_.front().first < receiver_utime - window_us) samples_.pop_front();
  if (static_cast<int>(samples_.size()) < o_.min_samples) return;
  std::vector<double> v;  // microseconds: exact in a double
  v.reserve(samples_.size());
  for (const auto& s : samples_) v.push_back(static_cast<double>(s.second));
  const auto m = static_cast<int64_t>(median(std::move(v)));
  const auto deadband_us = static_cast<int64_t>(o_.deadband_s * 1e6);
  const int64_t ahead = m > deadband_us ? m : 0;  // else latency
  if (std::llabs(ahead - estimate_us_) > deadband_us) {
    estimate_us_ = ahead;
    ++changes_;
  }
}

int64_t ClockOffset::to_receiver(int64_t sender_utime) {
  if (estimate_us_ <= applied_us_) {
    applied_us_ = estimate_us_;  // the stamps move forward: at once
  } else if (have_last_ && sender_utime > last_sender_) {
    const double dt = static_cast<double>(sender_utime - last_sender_);
    const auto step = static_cast<int64_t>(o_.slew * dt);  // slew < 1: the result still grows
    applied_us_ = std::min(estimate_us_, applied_us_ + std::max<int64_t>(step, 0));
  }
  have_last_ = true;
  last_sender_ = sender_utime;
  return sender_utime - applied_us_;
}

}  // namespace mbot
