// The board link on the bus: the MBot's message types (board_protocol.hpp, the board's wire
// convention undone by board_link.hpp) adapted to the course types the stack uses, in one place:
//   mbot_encoders_t (ticks[3], delta_ticks[3], delta_time) -> mbot_encoder_t  MBOT_ENCODERS
//   pose2D_t                                               -> odometry_t      ODOMETRY
//   mbot_imu_t (angles_rpy, angles_quat)                   -> mbot_imu_t      MBOT_IMU
//   mbot_motor_command_t (trans_v, angular_v) MBOT_MOTOR_COMMAND -> twist2D_t (vx, vy, wz)
// and the bridge that publishes a board's readings, running our firmware core on the host in
// pwm mode (then ODOMETRY, MBOT_WHEEL_PWM, MBOT_WHEEL_SPEEDS are the core's, as from the
// mbot_firmware process).
#pragma once

#include <mbot_lcm_msgs/mbot_encoder_t.hpp>
#include <mbot_lcm_msgs/mbot_imu_t.hpp>
#include <mbot_lcm_msgs/odometry_t.hpp>
#include <optional>

#include "board/board_link.hpp"
#include "board/wheel_loop.hpp"
#include "common/bus_lcm.hpp"
#include "mbot_firmware/firmware_lcm.hpp"

namespace mbot::board {

mbot_lcm_msgs::mbot_encoder_t to_lcm(const WheelTicks& t, int64_t utime);
mbot_lcm_msgs::odometry_t to_lcm(const Pose2D& p, int64_t utime);
mbot_lcm_msgs::mbot_imu_t to_lcm(const Imu& m, int64_t utime);

class BoardBridge {
 public:
  /// pwm: our firmware core (cfg) closes the wheel loops here and sends raw duty.
  BoardBridge(Bus& bus, const ChannelNames& name, BoardLink& link, const fw::FirmwareConfig& cfg,
              bool pwm);
  /// The board's readings on the bus, stamped with the board's time, or with `tick` (lockstep:
  /// the simulator's tick they belong to). In pwm mode the readings go to the host's wheel loop;
  /// in lockstep each one steps it at once, and what goes to the board (its duty) is returned.
  std::vector<uint8_t> publish(const Readings& r, std::optional<int64_t> tick, int64_t host_us);
  /// pwm mode in real time: one step of the host's wheel loop (its timer's), the duty to send.
  std::vector<uint8_t> loop_step(int64_t host_us);
  /// Lockstep, a tick without a reading: the last one again, at this tick.
  void publish_held(int64_t tick);
  /// A velocity command: the frame to send (velocity mode) or the core's setpoint (pwm mode).
  std::vector<uint8_t> command(float v, float w, int64_t host_us);
  /// RESET_ODOMETRY: to the board (velocity mode) or the core's odometry (pwm).
  std::vector<uint8_t> reset_odometry(float x, float y, float theta, int64_t host_us);
  /// Stop: a zero command (velocity mode) or zero duty (pwm).
  std::vector<uint8_t> stop(int64_t host_us);
  bool pwm_mode() const { return pwm_; }
  HostWheelLoop::Summary loop_summary() const { return loop_.summary(); }
  double loop_period_s() const { return loop_.core().config().control_dt_s; }
  bool loop_wants_rephase() { return loop_.wants_rephase(); }

 private:
  Bus& bus_;
  const ChannelNames& name_;
  BoardLink& link_;
  bool pwm_;
  HostWheelLoop loop_;
  fw::TickPublisher ticks_;
  mbot_lcm_msgs::mbot_encoder_t last_enc_{};
  mbot_lcm_msgs::odometry_t last_odom_{};
};

}  // namespace mbot::board
