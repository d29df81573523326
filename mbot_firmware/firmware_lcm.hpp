// LCM conversions of the firmware's messages (the host bridge's side of the hardware boundary).
#pragma once

#include <mbot_lcm_msgs/mbot_encoder_t.hpp>
#include <mbot_lcm_msgs/mbot_firmware_status_t.hpp>
#include <mbot_lcm_msgs/mbot_imu_t.hpp>
#include <mbot_lcm_msgs/mbot_motor_command_t.hpp>
#include <mbot_lcm_msgs/mbot_wheel_pwm_t.hpp>
#include <mbot_lcm_msgs/mbot_wheel_speeds_t.hpp>

#include "common/messages_lcm.hpp"
#include "mbot_firmware/core/firmware.hpp"

namespace mbot::fw {
/// MessageError for a non-finite gyro rate.
ImuSample from_lcm(const mbot_lcm_msgs::mbot_imu_t& m);
/// The command (v, w); MessageError when either is non-finite.
std::pair<float, float> from_lcm(const mbot_lcm_msgs::mbot_motor_command_t& m);
mbot_lcm_msgs::mbot_wheel_pwm_t pwm_to_lcm(const FirmwareOutputs& out, int64_t utime);
mbot_lcm_msgs::mbot_wheel_speeds_t speeds_to_lcm(const FirmwareOutputs& out, int64_t utime);
mbot_lcm_msgs::mbot_firmware_status_t status_to_lcm(const Firmware& fw, int64_t utime,
                                                    int64_t bad_messages);
/// One tick's outputs on the bus: MBOT_WHEEL_PWM, ODOMETRY, MBOT_WHEEL_SPEEDS, and
/// MBOT_FIRMWARE_STATUS at 10 Hz; logs watchdog changes. Returns the ODOMETRY message.
class TickPublisher {
 public:
  TickPublisher(Bus& bus, const ChannelNames& name) : bus_(bus), name_(name) {}
  mbot_lcm_msgs::odometry_t publish(const Firmware& fw, const FirmwareOutputs& out, int64_t utime);

 private:
  Bus& bus_;
  const ChannelNames& name_;
  int64_t last_status_ = -1'000'000;
  bool was_tripped_ = true;
};
}  // namespace mbot::fw
