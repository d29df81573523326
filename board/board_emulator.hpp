// An MBot control board as the host sees it: our firmware core (mbot_firmware/core) behind the
// HAL, speaking the stock firmware's serial protocol (board_protocol.hpp) with the stock
// firmware's behaviour where the host can tell:
//   - nothing is published and the motors stay off until the first timesync; the board's clock
//     is then its time since boot plus the offset the timesync gave;
//   - every control tick: ENCODERS, ODOMETRY, IMU, VEL, MOTOR_VEL, ANALOG_IN, MOTOR_PWM;
//   - VEL_CMD (body velocity), MOTOR_PWM_CMD (raw duty) and MOTOR_VEL_CMD (wheel speeds) choose
//     the drive mode; ODOMETRY_RESET and ENCODERS_RESET set the pose and the counts;
//   - the right wheel is mirrored, as on the MBot Classic: its ticks, speed and duty count
//     positive when the robot moves backwards.
// Where ours differs, on purpose: the velocity mode is our closed loop (the stock one is open
// loop), a velocity command older than the core's watchdog stops the wheels, and the host
// link's watchdog is any frame from the host (the stock one: timesyncs only) with a shorter
// timeout, so that an unplugged robot stops within 0.5 s.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "board/board_protocol.hpp"
#include "mbot_firmware/core/firmware.hpp"
#include "mbot_firmware/core/hal.hpp"

namespace mbot::board {

struct EmulatorOptions {
  double comms_timeout_s = 0.25;  ///< no frame from the host this long: motors off, silent
  float battery_v = 11.1f;        ///< what ANALOG_IN reports as the battery
};

enum class DriveMode { kVelocity, kPwm };

class BoardEmulator {
 public:
  explicit BoardEmulator(const fw::FirmwareConfig& cfg = {}, const EmulatorOptions& o = {});
  struct Received {
    uint16_t topic;
    int64_t utime;  ///< the host's stamp of the frame
  };
  /// Frames from the host, applied at once (a raw duty reaches the HAL now, not at the tick).
  std::vector<Received> receive(std::span<const uint8_t> bytes, fw::Hal& hal);
  /// One control tick: reads the HAL, steps the core, sets the duty; the frames to the host.
  std::vector<uint8_t> tick(fw::Hal& hal);
  /// The host went away (the USB cable): what was half received is dropped.
  void unplugged() { parser_.reset(); }

  bool comms_ok() const { return comms_ok_; }
  DriveMode mode() const { return mode_; }
  const fw::Firmware& firmware() const { return fw_; }
  const FrameParser::Stats& stats() const { return parser_.stats(); }
  int64_t clock_offset_us() const { return offset_us_; }

 private:
  void apply(const Frame& f, fw::Hal& hal);
  std::vector<uint8_t> frames(const fw::FirmwareOutputs& out, const fw::ImuSample& imu,
                              const float duty[2], int64_t now_us);

  fw::Firmware fw_;
  EmulatorOptions o_;
  FrameParser parser_;
  DriveMode mode_ = DriveMode::kVelocity;
  float host_duty_[2] = {0, 0};  ///< the robot's convention (forward positive)
  bool synced_ = false, comms_ok_ = false;
  int64_t offset_us_ = 0, last_host_us_ = 0, last_tick_us_ = -1;
  int64_t tick_offset_[2] = {0, 0};  ///< ENCODERS_RESET: the counts reported = HAL + offset
  int64_t last_ticks_[2] = {0, 0};
};

}  // namespace mbot::board
