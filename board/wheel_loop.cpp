// The wheel loops on the host (wheel_loop.hpp).
#include "board/wheel_loop.hpp"

#include <algorithm>

#include "common/median.hpp"

namespace mbot::board {

HostWheelLoop::HostWheelLoop(const fw::FirmwareConfig& cfg, int hold_periods)
    : core_(cfg),
      hold_us_(static_cast<int64_t>(std::max(hold_periods, 0) * cfg.control_dt_s * 1e6)),
      period_us_(static_cast<int64_t>(cfg.control_dt_s * 1e6)) {}

void HostWheelLoop::reading(const WheelTicks& e, int64_t board_us, int64_t host_us) {
  pending_ = e;
  pending_board_us_ = board_us, pending_host_us_ = host_us;
  last_reading_host_us_ = host_us;
  arrivals_.ran_at(host_us);
}

std::optional<HostWheelLoop::Step> HostWheelLoop::step(int64_t host_us) {
  if (last_reading_host_us_ < 0) return std::nullopt;
  steps_.ran_at(host_us);
  Step s;
  if (pending_) {
    fw::FirmwareInputs in;
    in.now_us = board_now_us_ = pending_board_us_;
    in.ticks[0] = pending_->ticks[0], in.ticks[1] = pending_->ticks[1];
    in.imu = imu_;
    s.out = core_.step(in);
    s.board_us = pending_board_us_;
    duty_[0] = s.out->pwm[0], duty_[1] = s.out->pwm[1];
    ages_.push_back(static_cast<double>(host_us - pending_host_us_));
    recent_ages_.push_back(ages_.back());
    pending_.reset();
    ++fresh_;
  } else if (host_us - last_reading_host_us_ <= hold_us_) {
    ++held_;
  } else {
    duty_[0] = duty_[1] = 0;
    ++stopped_;
  }
  s.duty[0] = duty_[0], s.duty[1] = duty_[1];
  return s;
}

bool HostWheelLoop::wants_rephase() {
  if (static_cast<int>(recent_ages_.size()) < kAgeWindow) return false;
  const double m = median(recent_ages_), p = static_cast<double>(period_us_);
  recent_ages_.clear();
  if (m >= 0.25 * p && m <= 0.75 * p) return false;
  ++rephases_;
  return true;
}

HostWheelLoop::Summary HostWheelLoop::summary() const {
  Summary s;
  s.steps = steps_.summary(), s.arrivals = arrivals_.summary();
  s.fresh = fresh_, s.held = held_, s.stopped = stopped_, s.rephases = rephases_;
  if (ages_.empty()) return s;
  std::vector<double> a = ages_;
  std::sort(a.begin(), a.end());
  s.age_p50_us = sorted_quantile(a, 0.5), s.age_p99_us = sorted_quantile(a, 0.99);
  s.age_max_us = a.back();
  return s;
}

}  // namespace mbot::board
