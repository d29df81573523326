// The simulator's control board on a pseudo-terminal (board_device.hpp).
#include "sim/board_device.hpp"

#include <poll.h>

namespace mbot::sim {

namespace {

// The board's hardware: the simulated robot. The IMU is read once per tick.
class SimHal : public fw::Hal {
 public:
  explicit SimHal(Simulator& s) : s_(s) {}
  int64_t encoder_ticks(int wheel) override { return s_.ticks(wheel); }
  fw::ImuSample read_imu() override {
    const auto r = s_.imu();
    return {r.gyro[2], r.accel[0], r.accel[1], true};
  }
  void set_pwm(float left, float right) override { s_.set_pwm(left, right); }
  int64_t micros() override { return s_.now_us(); }

 private:
  Simulator& s_;
};

}  // namespace

BoardDevice::BoardDevice(const std::string& link, const fw::FirmwareConfig& cfg,
                         const board::EmulatorOptions& o)
    : link_(link), emu_(cfg, o) {
  plug();
}

void BoardDevice::plug() {
  if (pty_) return;
  pty_ = std::make_unique<forklift::PtyMaster>(link_);
  slave_ = pty_->slave_path();
}

void BoardDevice::unplug() {
  pty_.reset();
  emu_.unplugged();
}

void BoardDevice::tick(Simulator& sim, int64_t wall_us) {
  if (wall_us >= 0 && pty_) tick_timing_.ran_at(wall_us);
  SimHal hal(sim);
  const auto bytes = emu_.tick(hal);
  if (pty_ && !bytes.empty()) pty_->write_all(bytes);
}

bool BoardDevice::service(Simulator& sim, int64_t wall_us) {
  if (!pty_) return false;
  SimHal hal(sim);
  bool sync = false;
  uint8_t buf[1024];
  for (size_t n; (n = pty_->read_some(buf)) > 0;) {
    for (const auto& r : emu_.receive(std::span(buf, n), hal)) {
      if (r.topic == board::kTimesync) sync = true;
      if (r.topic == board::kVelCmd || r.topic == board::kMotorPwmCmd)
        latency_us_.push_back(static_cast<double>(wall_us - r.utime));
    }
  }
  return sync;
}

bool BoardDevice::wait_for_tick_end(Simulator& sim, int64_t wall_us, int timeout_ms) {
  for (int i = 0; i <= timeout_ms && pty_; ++i) {
    if (service(sim, wall_us)) return true;
    pollfd p{pty_->fd(), POLLIN, 0};
    ::poll(&p, 1, 1);
  }
  return false;
}

}  // namespace mbot::sim
