// Firmware message conversions.
#include "mbot_firmware/firmware_lcm.hpp"

#include <cmath>

namespace mbot::fw {

ImuSample from_lcm(const mbot_lcm_msgs::mbot_imu_t& m) {
  if (!std::isfinite(m.gyro[2])) throw MessageError("IMU message with a non-finite gyro rate");
  ImuSample s;
  s.gyro_z = m.gyro[2];
  s.accel_x = m.accel[0];
  s.accel_y = m.accel[1];
  s.valid = true;
  return s;
}

std::pair<float, float> from_lcm(const mbot_lcm_msgs::mbot_motor_command_t& m) {
  if (!std::isfinite(m.trans_v) || !std::isfinite(m.angular_v))
    throw MessageError("non-finite motor command");
  return {m.trans_v, m.angular_v};
}

mbot_lcm_msgs::mbot_wheel_pwm_t pwm_to_lcm(const FirmwareOutputs& out, int64_t utime) {
  mbot_lcm_msgs::mbot_wheel_pwm_t pwm{};
  pwm.utime = utime;
  pwm.left_pwm = out.pwm[0];
  pwm.right_pwm = out.pwm[1];
  return pwm;
}

mbot_lcm_msgs::mbot_wheel_speeds_t speeds_to_lcm(const FirmwareOutputs& out, int64_t utime) {
  mbot_lcm_msgs::mbot_wheel_speeds_t ws{};
  ws.utime = utime;
  ws.left_cmd = out.wheel_sp[0], ws.right_cmd = out.wheel_sp[1];
  ws.left_meas = out.wheel_meas[0], ws.right_meas = out.wheel_meas[1];
  ws.left_pwm = out.pwm[0], ws.right_pwm = out.pwm[1];
  ws.v_cmd = out.v_sp, ws.w_cmd = out.w_sp, ws.v_meas = out.v_meas, ws.w_meas = out.w_meas;
  return ws;
}

mbot_lcm_msgs::mbot_firmware_status_t status_to_lcm(const Firmware& fw, int64_t utime,
                                                    int64_t bad_messages) {
  mbot_lcm_msgs::mbot_firmware_status_t st{};
  st.utime = utime;
  st.watchdog_tripped = fw.watchdog_tripped();
  st.watchdog_trips = fw.watchdog_trips();
  st.calibration_loaded = fw.config().calibration.loaded;
  st.last_command_utime = fw.last_command_us();
  st.bad_messages = static_cast<int32_t>(bad_messages);
  return st;
}

mbot_lcm_msgs::odometry_t TickPublisher::publish(const Firmware& fw, const FirmwareOutputs& out,
                                                 int64_t utime) {
  bus_.publish(name_("MBOT_WHEEL_PWM"), pwm_to_lcm(out, utime));
  const auto& p = fw.odometry().pose();
  const auto odom = to_lcm<mbot_lcm_msgs::odometry_t>({utime, {p.x, p.y, p.theta}});
  bus_.publish(name_("ODOMETRY"), odom);
  bus_.publish(name_("MBOT_WHEEL_SPEEDS"), speeds_to_lcm(out, utime));
  if (fw.watchdog_tripped() != was_tripped_) {
    if (fw.watchdog_tripped())
      spdlog::warn("firmware: watchdog tripped: no motor command for {:.2f} s, motors stopped",
                   fw.config().watchdog_timeout_s);
    else
      spdlog::info("firmware: motor commands arriving, watchdog clear");
    was_tripped_ = fw.watchdog_tripped();
  }
  if (utime - last_status_ >= 100'000) {
    bus_.publish(name_("MBOT_FIRMWARE_STATUS"), status_to_lcm(fw, utime, bus_.bad_messages()));
    last_status_ = utime;
  }
  return odom;
}

}  // namespace mbot::fw
