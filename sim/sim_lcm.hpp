// The simulator process's side of the bus: its sensor messages and the lockstep barrier.
#pragma once

#include <atomic>
#include <functional>
#include <mbot_lcm_msgs/mbot_encoder_t.hpp>
#include <mbot_lcm_msgs/mbot_imu_t.hpp>
#include <mbot_lcm_msgs/pose_xyt_t.hpp>
#include <mbot_lcm_msgs/sim_collision_t.hpp>
#include <mbot_lcm_msgs/timestamp_t.hpp>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include "common/bus_lcm.hpp"
#include "sim/simulator.hpp"

namespace mbot::sim {

/// MBOT_ENCODERS at utime: cumulative ticks and the deltas since last_ticks (updated).
mbot_lcm_msgs::mbot_encoder_t encoders_to_lcm(const Simulator& s, int64_t utime,
                                              int64_t last_ticks[2]);
mbot_lcm_msgs::mbot_imu_t to_lcm(const ImuReading& r, int64_t utime);
mbot_lcm_msgs::sim_collision_t collision_to_lcm(const Simulator& s, int64_t utime);

/// What the simulator publishes every control tick (MBOT_ENCODERS last: the firmware's trigger).
struct TickMessages {
  mbot_lcm_msgs::timestamp_t timesync;
  mbot_lcm_msgs::pose_xyt_t truth;
  mbot_lcm_msgs::mbot_imu_t imu;
  mbot_lcm_msgs::mbot_encoder_t encoders;
};
/// The sensors at the simulator's time; last_ticks (the previous tick's) is updated.
TickMessages tick_messages(Simulator& s, int64_t last_ticks[2], bool read_imu = true);

/// Publishes SIM_COLLISION when the count changes (with a warning) and at 1 Hz otherwise.
class CollisionReporter {
 public:
  void update(Bus& bus, const std::string& channel, const Simulator& s, int64_t utime);

 private:
  int last_ = 0;
  int64_t last_pub_ = -1'000'000;
};

/// Real-time pacing: handles the bus until the wall clock reaches sim time / speed (since
/// wall0_s, in steady-clock seconds) or stop is set.
/// A device to serve while pacing (its descriptor, < 0 when none, and what to do when it has
/// bytes or a millisecond has passed).
struct PacedDevice {
  std::function<int()> fd;
  std::function<void()> serve;
};
void pace(Bus& bus, double wall0_s, int64_t sim_us, double speed, const std::atomic<bool>& stop,
          const PacedDevice& device = {});
/// The wall clock in microseconds since the epoch (metrics: the board's command latency).
int64_t wall_us();
/// Steady-clock seconds (for pace).
double steady_seconds();

/// Lockstep: after each tick the simulator waits for a SIM_ACK of that tick from every
/// participant. Participants may still be starting: the tick's trigger is re-sent every 0.5 s
/// while waiting (they ignore a tick they have already handled, and acknowledge it again).
/// With absent_after_s > 0, a participant that has not acknowledged a tick (after the first)
/// within that many wall seconds is taken as gone (killed, crashed): the ticks go on without it
/// (absent() is then true) until it acknowledges anything again (restarted), when it is waited
/// for again. 0: it is waited for (10 s, then the simulator stops).
class Lockstep {
 public:
  /// participants: comma-separated names ("" = not in lockstep); ack_channel: SIM_ACK.
  Lockstep(Bus& bus, const std::string& participants, const std::string& ack_channel,
           double absent_after_s = 0.0);
  bool active() const { return !names_.empty(); }
  /// Some participant is gone (see absent_after_s).
  bool absent() const { return !absent_.empty(); }
  /// While one is gone, paces the ticks at 1x real time (the others must not outrun what the
  /// dead process misses); returns at once otherwise.
  void pace_while_absent(int64_t sim_us, const std::atomic<bool>& stop, const PacedDevice& device);
  /// Starts waiting for the acknowledgements of the tick at utime (before publishing its trigger).
  void begin(int64_t utime);
  /// Waits for every acknowledgement of the tick (30 s for the first, 10 s after), calling resend
  /// every 0.5 s. False on a timeout (the missing names are logged); true when all came or stop
  /// was set.
  bool wait(const std::function<void()>& resend, const std::atomic<bool>& stop);

 private:
  bool complete() const;
  Bus& bus_;
  std::set<std::string> names_, acked_, absent_;
  double absent_after_s_;
  double absent_wall0_ = -1;  ///< wall - sim seconds since a participant went (-1: none gone)
  int64_t waiting_for_ = -1;
};

}  // namespace mbot::sim

#include <mbot_lcm_msgs/pallets_t.hpp>

#include "forklift/serial_port.hpp"
#include "sim/warehouse.hpp"

namespace mbot::sim {

mbot_lcm_msgs::pallets_t to_lcm(const Warehouse& w, int64_t utime);

/// The forklift side of the simulator process: the emulated servo bus on a pseudo-terminal
/// (when servo_link is not empty: a symbolic link to the slave device, what the forklift
/// driver opens as --port) and TRUE_PALLETS at 10 Hz. The servos answer on a thread of their
/// own, as real ones answer whatever the rest of the robot is doing: a request is answered in
/// well under a millisecond even while the simulator renders a camera frame or waits for a tick.
class WarehouseLink {
 public:
  WarehouseLink(const World& world, const WarehouseOptions& o, const std::string& servo_link);
  ~WarehouseLink();
  WarehouseLink(const WarehouseLink&) = delete;
  WarehouseLink& operator=(const WarehouseLink&) = delete;
  /// Steps the pallets and forks to the simulator's time and publishes; with
  /// lidar_sees_pallets the pallets become the simulator's lidar boxes.
  void update(Bus& bus, const std::string& channel, Simulator& s);
  const Warehouse& warehouse() const { return wh_; }

 private:
  void answer_servos();  // the servo thread: requests in, replies out

  Warehouse wh_;
  std::unique_ptr<forklift::PtyMaster> pty_;
  std::mutex servo_mutex_;  // the servo registers: written by requests, read by the steps
  std::atomic<bool> stop_{false};
  std::thread servo_thread_;
  int64_t last_us_ = -1, last_pub_ = -1'000'000;
};

}  // namespace mbot::sim

#include "mbot_firmware/core/firmware.hpp"
#include "sim/camera.hpp"

namespace mbot::sim {

/// The camera of the simulator process: a frame every 1/rate of simulated time, exposed over
/// exposure_ms of the robot's true motion, on CAMERA_IMAGE (raw 8-bit gray; docs/forklift.md has
/// the bandwidth measured). utime = the middle of the exposure.
class CameraLink {
 public:
  CameraLink(const World& world, const CameraOptions& o, uint64_t seed);
  void update(Bus& bus, const std::string& channel, const Simulator& s, const Warehouse& w);
  int frames() const { return frames_; }

 private:
  CameraRenderer cam_;
  std::mt19937_64 rng_;
  std::vector<TimedPose> history_;
  int64_t next_us_;
  int frames_ = 0;
};

}  // namespace mbot::sim

namespace CLI {
class App;
}

namespace mbot::sim {

/// The sim process's command line and settings ([sim], [camera]).
struct SimProcessOptions {
  SimConfig sim;
  CameraOptions camera;
  std::string world_path, task_path, servo_port, lidar_port, board_port, board_stats;
  int rt_priority = 0;          ///< SCHED_FIFO for the emulated devices' timing (real time)
  fw::FirmwareConfig firmware;  ///< the emulated board's firmware ([firmware] of --config)
  uint64_t seed = 1;
  double speed = 1.0, duration = 0.0;
  double lockstep_absent_s = 0.0;  ///< see Lockstep: a participant gone this long is not waited for
  bool camera_on = false;
  void add_to(CLI::App& app, settings::Settings& s);
};

}  // namespace mbot::sim
