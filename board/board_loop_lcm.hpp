// The board_link process's loop: the port, the clock, the bus and the link, in real time (poll
// on the port and the bus together, commands out at once) or in lockstep (one step per tick).
#pragma once

#include <atomic>
#include <chrono>
#include <optional>
#include <string>

#include "board/board_lcm.hpp"
#include "board/board_port.hpp"
#include "common/realtime.hpp"

namespace mbot::board {

class LinkLoop {
 public:
  /// bus_clock: the time is the bus's MBOT_TIMESYNC (else the wall clock, published there).
  /// after: in lockstep, a tick waits for that device's driver to be done with it
  /// (SIM_DEVICE_BYTES "<after>_host"), so that its messages of the tick come first, as the
  /// simulator's own would. commander: in lockstep, a tick's commands go to the board once that
  /// participant (the controller) has acknowledged the tick, so they reach the board within the
  /// tick that caused them, as the mbot_firmware process gets them.
  LinkLoop(Bus& bus, const ChannelNames& name, BoardLink& link, BoardBridge& bridge,
           std::string lockstep, bool bus_clock, std::string after = "",
           std::string commander = "");
  void run(const std::atomic<bool>& stop);
  /// Stops the robot, says what happened, writes the pwm loop's timing (when asked).
  void finish(const std::string& timing_json);

 private:
  double steady_s() const;
  int64_t host_us() const;  ///< the clock sent to the board
  static int64_t wall_us();
  void say(std::vector<std::string>& said);
  void service_realtime();
  /// pwm mode in real time: the wheel loop's timer, armed half a period after the first reading
  /// (so that a reading late by up to half a period is still the step's), and its step when due.
  void run_wheel_loop(bool got_reading, std::vector<std::string>& said);
  void on_tick(int64_t t);
  void try_tick();
  void end_tick(int64_t t);
  Readings read_tick();
  /// To the board now (real time) or at the next tick (lockstep).
  void send(std::vector<uint8_t> bytes);
  /// The velocity command to send: the controller's, or zero while the lidar is silent.
  void guard_lidar(int64_t now);
  /// A stop to the board when the commands stopped coming (the controller died).
  void guard_commands(int64_t now);

  Bus& bus_;
  const ChannelNames& name_;
  BoardLink& link_;
  BoardBridge& bridge_;
  BoardPort port_;
  std::string lockstep_, after_, commander_;
  bool bus_clock_;
  int64_t tick_pending_ = -1, after_done_ = -1;
  int64_t awaiting_ = -1, commander_acked_ = -1;  ///< the tick waiting for the commander
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
  int64_t sync_utime_ = -1;
  double sync_at_s_ = 0;
  int64_t last_tick_ = -1;
  bool sent_sync_ = false;
  std::vector<uint8_t> pending_cmd_, pending_;  ///< lockstep: for the next tick
  int64_t held_ticks_ = 0, commands_ = 0;
  int64_t last_lidar_us_ = -1;  ///< host time of the last LIDAR (-1: never heard)
  bool lidar_hold_ = false;
  int64_t last_cmd_us_ = -1;  ///< host time of the last moving command (-1: stopped)
  int command_stops_ = 0;
  int lidar_holds_ = 0;
  PeriodicTimer timer_;
  uint64_t missed_deadlines_ = 0;
};

}  // namespace mbot::board
