#include "common/host_clock_lcm.hpp"

#include <spdlog/spdlog.h>

#include <mbot_lcm_msgs/timestamp_t.hpp>

namespace mbot {

HostClock::HostClock(Bus& bus, const std::string& timesync, bool lockstep) : lockstep_(lockstep) {
  bus.subscribe<mbot_lcm_msgs::timestamp_t>(timesync, [this](const auto& m) {
    if (!guard_.accept(m.utime)) return;  // one stray stamp does not move the host's clock
    sync_utime_ = m.utime;
    sync_at_ = std::chrono::steady_clock::now();
  });
}

std::optional<int64_t> HostClock::now_us() const {
  if (!sync_utime_ || lockstep_) return sync_utime_;
  const auto since = std::chrono::steady_clock::now() - sync_at_;
  return *sync_utime_ + std::chrono::duration_cast<std::chrono::microseconds>(since).count();
}

OdometryClock::OdometryClock(Bus& bus, const std::string& timesync, bool lockstep,
                             std::string who, ClockOffsetOptions o)
    : host_(bus, timesync, lockstep), offset_(o), who_(std::move(who)) {}

int64_t OdometryClock::to_host(int64_t odometry_utime) {
  if (const auto now = host_.now_us()) offset_.on_arrival(odometry_utime, *now);
  if (offset_.estimate_us() != told_us_) {
    told_us_ = offset_.estimate_us();
    if (told_us_ > 0)
      spdlog::warn("{}: ODOMETRY stamped {:.3f} s ahead of the host's clock (MBOT_TIMESYNC): "
                   "its times taken {:.3f} s earlier",
                   who_, told_us_ * 1e-6, told_us_ * 1e-6);
    else
      spdlog::info("{}: ODOMETRY back on the host's clock", who_);
  }
  return offset_.to_receiver(odometry_utime);
}

}  // namespace mbot
