// The simulator's devices on pseudo-terminals (devices_lcm.hpp).
#include "sim/devices_lcm.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <fstream>
#include <mbot_lcm_msgs/mbot_wheel_pwm_t.hpp>
#include <mbot_lcm_msgs/sim_device_bytes_t.hpp>

#include "mbot_firmware/firmware_settings.hpp"

namespace mbot::sim {

namespace {

std::atomic<int> g_board_plug{0};  // SIGUSR1: the board's cable out, or back in
std::atomic<int> g_lidar_plug{0};  // SIGUSR2: the lidar's

template <class Device>
void toggle_plug(Device& d, std::atomic<int>& requests, const char* what, int64_t t) {
  for (; requests > 0; --requests) {
    if (d.plugged())
      d.unplug();
    else
      d.plug();
    spdlog::warn("sim: {} {} at t={:.3f} s", what, d.plugged() ? "plugged in" : "unplugged",
                 t * 1e-6);
  }
}

}  // namespace

DeviceLinks::DeviceLinks(Bus& bus, const ChannelNames& name, SimProcessOptions& o, Simulator& sim)
    : bus_(bus),
      bytes_channel_(name("SIM_DEVICE_BYTES")),
      sim_(sim),
      pwm_hold_s_(o.sim.pwm_hold_s) {
  if (!o.lidar_port.empty()) {
    lidar_.emplace(o.lidar_port);
    spdlog::info("sim: RPLIDAR A1 on {} -> {} (SIGUSR2: unplug / plug)", o.lidar_port,
                 lidar_->slave_path());
    std::signal(SIGUSR2, [](int) { ++g_lidar_plug; });
    bus_.subscribe<mbot_lcm_msgs::sim_device_bytes_t>(bytes_channel_, [this](const auto& m) {
      if (m.device == "lidar_host") lidar_host_written_ = m.written;
    });
  }
  if (!o.board_port.empty()) {
    o.firmware.calibration = fw::default_calibration();
    board_.emplace(o.board_port, o.firmware);
    spdlog::info("sim: MBot board on {} -> {} (SIGUSR1: unplug / plug)", o.board_port,
                 board_->slave_path());
    std::signal(SIGUSR1, [](int) { ++g_board_plug; });
  } else {
    bus_.subscribe<mbot_lcm_msgs::mbot_wheel_pwm_t>(name("MBOT_WHEEL_PWM"), [this](const auto& m) {
      sim_.set_pwm(m.left_pwm, m.right_pwm);
      last_pwm_us_ = sim_.now_us();
    });
  }
}

void DeviceLinks::begin_tick(int64_t t) {
  if (!board_) {
    if (last_pwm_us_ >= 0 && (t - last_pwm_us_) * 1e-6 > pwm_hold_s_) {
      sim_.set_pwm(0, 0);
      spdlog::warn("sim: no MBOT_WHEEL_PWM for {:.2f} s at t={:.2f} s: the motor outputs go low",
                   pwm_hold_s_, t * 1e-6);
      last_pwm_us_ = -1;
    }
    return;
  }
  toggle_plug(*board_, g_board_plug, "board", t);
  board_->tick(sim_, wall_us());
}

bool DeviceLinks::lidar_scan(const std::optional<LaserScan>& scan, int64_t t, bool lockstep) {
  if (!lidar_) return false;
  toggle_plug(*lidar_, g_lidar_plug, "lidar", t);
  lidar_->update(scan ? &*scan : nullptr);
  if (lockstep) resend(t);
  return true;
}

void DeviceLinks::resend(int64_t t) {
  if (lidar_)
    bus_.publish(bytes_channel_, mbot_lcm_msgs::sim_device_bytes_t{t, "lidar", lidar_->written()});
}

void DeviceLinks::end_tick(int64_t t, bool lockstep) {
  if (!lockstep) {
    if (board_) board_->service(sim_, wall_us());
    return;
  }
  if (board_ && board_->plugged() && !board_->wait_for_tick_end(sim_, wall_us(), 500))
    spdlog::warn("sim: no end of tick from board_link at t={:.2f} s", t * 1e-6);
  if (lidar_ && !lidar_->catch_up(lidar_host_written_, 500))
    spdlog::warn("sim: the lidar driver's bytes did not all come by t={:.2f} s", t * 1e-6);
}

PacedDevice DeviceLinks::paced() {
  PacedDevice p;
  if (board_) {
    p.fd = [this] { return board_->fd(); };
    p.serve = [this] { board_->service(sim_, wall_us()); };
  }
  return p;
}

void DeviceLinks::report(const std::string& json_path) const {
  if (!board_) return;
  auto l = board_->command_latency_us();
  std::sort(l.begin(), l.end());
  auto at = [&](double q) {
    return l.empty() ? 0.0 : l[static_cast<size_t>(q * static_cast<double>(l.size() - 1))];
  };
  const auto& st = board_->emulator().stats();
  spdlog::info(
      "sim: board: {} commands, latency p50 {:.0f} us, p99 {:.0f} us, max {:.0f} us; {} frames "
      "in, {} bad checksums, {} watchdog trips",
      l.size(), at(0.5), at(0.99), at(1.0), st.frames, st.bad_checksums,
      board_->emulator().firmware().watchdog_trips());
  if (json_path.empty()) return;
  const auto tt = board_->tick_timing().summary();
  std::ofstream f(json_path);
  f << fmt::format(
      "{{\"commands\": {}, \"latency_p50_us\": {:.1f}, \"latency_p99_us\": {:.1f}, "
      "\"latency_max_us\": {:.1f}, \"board_tick_jitter_p50_us\": {:.1f}, "
      "\"board_tick_jitter_p99_us\": {:.1f}, \"board_tick_jitter_max_us\": {:.1f}}}\n",
      l.size(), at(0.5), at(0.99), at(1.0), tt.jitter_p50_us, tt.jitter_p99_us, tt.jitter_max_us);
}

}  // namespace mbot::sim
