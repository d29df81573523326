// The simulator's devices on pseudo-terminals, on the process's side: the MBot board
// (board_device.hpp, --board-port) and the RPLIDAR (lidar_link.hpp, --lidar-port), their cables
// (SIGUSR1 pulls or replugs the board's, SIGUSR2 the lidar's), their lockstep handshakes (the
// board_link's end-of-tick timesync; sim_device_bytes_t byte counts with rplidar_driver), and the
// board's command latency at exit.
#pragma once

#include <optional>
#include <string>

#include "common/bus_lcm.hpp"
#include "sim/board_device.hpp"
#include "sim/lidar_link.hpp"
#include "sim/sim_lcm.hpp"

namespace mbot::sim {

class DeviceLinks {
 public:
  /// Opens the devices the options name; without a board, MBOT_WHEEL_PWM drives the wheels.
  DeviceLinks(Bus& bus, const ChannelNames& name, SimProcessOptions& o, Simulator& sim);
  bool board() const { return board_.has_value(); }
  /// Before the tick's messages: the cables, then the board reads its sensors and writes.
  void begin_tick(int64_t t);
  /// The lidar's finished turn: to the emulated lidar (true) or not taken (false: publish it).
  bool lidar_scan(const std::optional<LaserScan>& scan, int64_t t, bool lockstep);
  /// Lockstep: the tick again, for a participant that missed it.
  void resend(int64_t t);
  /// After the tick: what the hosts sent (in lockstep, all they said they sent).
  void end_tick(int64_t t, bool lockstep);
  PacedDevice paced();
  /// The board's command latency in the log and in `json_path` (when given).
  void report(const std::string& json_path) const;

 private:
  Bus& bus_;
  std::string bytes_channel_;
  Simulator& sim_;
  double pwm_hold_s_;
  int64_t last_pwm_us_ = -1;  ///< sim time of the last MBOT_WHEEL_PWM (-1: none, or let go)
  std::optional<BoardDevice> board_;
  std::optional<LidarLink> lidar_;
  int64_t lidar_host_written_ = 0;
};

}  // namespace mbot::sim
