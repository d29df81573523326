// The simulator's control board as a device: the MBot board emulator (board/board_emulator.hpp:
// our firmware core behind the HAL, the stock firmware's serial protocol) on a pseudo-terminal
// (`sim --board-port LINK`), with the simulated wheels, encoders and IMU behind its HAL, so that
// board_link reads and drives the simulated robot as it would the real board. The firmware then
// runs here, not in the mbot_firmware process: the simulator publishes neither MBOT_ENCODERS nor
// MBOT_IMU, and takes no MBOT_WHEEL_PWM.
//
// Each control tick the board steps and writes its frames (before the tick is published); what
// the host sends is applied as it arrives (service(): a raw duty reaches the wheels at once). In
// lockstep, the host ends each tick with a timesync, and wait_for_tick_end() reads until it, so
// a run does not depend on how fast the pseudo-terminal passes bytes on.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "board/board_emulator.hpp"
#include "board/board_link.hpp"
#include "forklift/serial_port.hpp"
#include "sim/simulator.hpp"

namespace mbot::sim {

class BoardDevice {
 public:
  BoardDevice(const std::string& link, const fw::FirmwareConfig& cfg,
              const board::EmulatorOptions& o = {});
  /// One control tick at the simulator's time (wall_us: when, for the tick timing).
  void tick(Simulator& sim, int64_t wall_us = -1);
  /// What the host sent, applied now; wall_us (the host's clock of its stamps) for the latency.
  /// True when a timesync was among it.
  bool service(Simulator& sim, int64_t wall_us);
  /// Services until the host's end-of-tick timesync (up to timeout polls of 1 ms).
  bool wait_for_tick_end(Simulator& sim, int64_t wall_us, int timeout_ms);
  /// The USB cable: the pseudo-terminal goes away (the host sees the device vanish); the board
  /// goes on running on its battery. plug() brings a new one back at the same link.
  void unplug();
  void plug();
  bool plugged() const { return pty_ != nullptr; }
  int fd() const { return pty_ ? pty_->fd() : -1; }
  const std::string& slave_path() const { return slave_; }
  const board::BoardEmulator& emulator() const { return emu_; }
  /// Host stamp to arrival, us, of every command (velocity, duty) received.
  const std::vector<double>& command_latency_us() const { return latency_us_; }
  /// The wall-clock periods of the board's ticks (while plugged in): the emulated board's own
  /// timing, which the host's loop inherits.
  const board::LoopTiming& tick_timing() const { return tick_timing_; }

 private:
  std::string link_, slave_;
  std::unique_ptr<forklift::PtyMaster> pty_;
  board::BoardEmulator emu_;
  std::vector<double> latency_us_;
  board::LoopTiming tick_timing_;
};

}  // namespace mbot::sim
