// The wheel loops on the host (the board link's pwm mode): our firmware core, stepped by a host
// timer at the core's control period, as a wheel loop on a computer is (ros2_control's update
// loop, PX4's rate loop), not by the arrival of the board's readings, which a serial port passes on
// late by its kernel worker's scheduling. Each step takes the newest encoder reading that arrived
// since the last step, in the board's time (so the core's dt stays the board's); a step without a
// new one holds the last duty while the last reading is recent, and stops the wheels when it is
// not (the board went quiet: no measurement, no drive).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "board/board_link.hpp"
#include "mbot_firmware/core/firmware.hpp"

namespace mbot::board {

class HostWheelLoop {
 public:
  /// hold_periods: how many control periods a step may go on with the last duty without a new
  /// reading (a reading late by the serial link); beyond that it stops the wheels.
  explicit HostWheelLoop(const fw::FirmwareConfig& cfg, int hold_periods = 3);

  /// A reading arrived at host time host_us; board_us is its time on the board's clock.
  void reading(const WheelTicks& e, int64_t board_us, int64_t host_us);
  void imu(const fw::ImuSample& s) { imu_ = s; }
  /// The velocity setpoint, stamped with the board's time of the last reading.
  void command(float v, float w) { core_.set_command(v, w, board_now_us_); }

  struct Step {
    float duty[2] = {0, 0};
    /// The core stepped on a new reading: its outputs (odometry, wheel speeds) and their time.
    std::optional<fw::FirmwareOutputs> out;
    int64_t board_us = 0;
  };
  /// One loop step at host time host_us; nothing (no duty) before the first reading.
  std::optional<Step> step(int64_t host_us);
  /// The readings have drifted against the steps (a board's clock runs at its own rate): the
  /// median age of the last kAgeWindow readings at their step is out of a quarter to three
  /// quarters of a period. The timer should start again half a period after the next reading.
  /// Asking clears the window.
  bool wants_rephase();
  static constexpr int kAgeWindow = 64;

  fw::Firmware& core() { return core_; }
  const fw::Firmware& core() const { return core_; }

  struct Summary {
    LoopTiming::Summary steps;     ///< the loop's own periods
    LoopTiming::Summary arrivals;  ///< the readings' arrivals at the host
    int64_t fresh = 0, held = 0, stopped = 0;  ///< steps on a new reading, holding, stopping
    int64_t rephases = 0;
    double age_p50_us = 0, age_p99_us = 0, age_max_us = 0;  ///< arrival to use, fresh steps
  };
  Summary summary() const;

 private:
  fw::Firmware core_;
  int64_t hold_us_;
  fw::ImuSample imu_;
  std::optional<WheelTicks> pending_;  ///< the newest reading not yet used
  int64_t pending_board_us_ = 0, pending_host_us_ = 0;
  int64_t board_now_us_ = 0, last_reading_host_us_ = -1;
  float duty_[2] = {0, 0};
  LoopTiming steps_, arrivals_;
  std::vector<double> ages_, recent_ages_;
  int64_t period_us_;
  int64_t fresh_ = 0, held_ = 0, stopped_ = 0, rephases_ = 0;
};

}  // namespace mbot::board
