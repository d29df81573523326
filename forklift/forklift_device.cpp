#include "forklift/forklift_device.hpp"

#include <spdlog/spdlog.h>

#include <stdexcept>

namespace mbot::forklift {

void ForkliftDevice::connect(double now_s) {
  last_try_s_ = now_s;
  try {
    if (!lift_) {
      port_ = std::make_unique<SerialPort>(o_.port, o_.baud);
      bus_ = std::make_unique<DynamixelBus>(*port_, o_.bus);
      lift_ = std::make_unique<Forklift>(*bus_, o_);
    }
    if (lift_->start()) {
      // the height the servos stand at, held (height_mm is only measured from the next update)
      spdlog::info("forklift: {} on {} at {} bit/s, forks held at {:.1f} mm", o_.design, o_.port,
                   o_.baud, lift_->status().target_mm);
    } else if (lift_->status().error != last_error_) {
      spdlog::error("forklift: {}", lift_->status().error);
      last_error_ = lift_->status().error;
    }
  } catch (const std::exception& e) {
    if (offline_.error != e.what()) spdlog::error("forklift: {}", e.what());
    offline_.fault = true;
    offline_.error = e.what();
    lift_.reset();
    bus_.reset();
    port_.reset();
  }
}

const ForkliftStatus& ForkliftDevice::cycle(double now_s,
                                            const std::optional<ForkliftCommand>& command) {
  const bool due = now_s - last_try_s_ >= 1.0;
  if ((!lift_ || lift_->status().fault) && due) connect(now_s);
  if (!lift_) return offline_;
  if (command) {
    try {
      lift_->command(*command);
      // A bus that still does not answer drops the command: said, not silent (the status shows
      // the fault; the sender may retry).
      if (lift_->status().fault)
        spdlog::warn("forklift: command not carried out: {}", lift_->status().error);
    } catch (const std::invalid_argument& e) {
      spdlog::warn("forklift: command refused: {}", e.what());
    }
  }
  const ForkliftStatus& st = lift_->update(1.0 / o_.update_hz);
  if (st.fault && st.error != last_error_) spdlog::error("forklift: {} (servos stopped)", st.error);
  last_error_ = st.fault ? st.error : "";
  return st;
}

void ForkliftDevice::stop() {
  if (lift_) lift_->stop();
}

}  // namespace mbot::forklift
