// The firmware's hardware abstraction: the few things the core needs from a board.
// A board (the RP2040 build, the host LCM bridge, a unit test) implements this; the core never
// touches registers, clocks or buses directly.
#pragma once

#include <cstdint>

namespace mbot::fw {

struct ImuSample {
  float gyro_z = 0.0f;                   ///< rad/s, counter-clockwise positive
  float accel_x = 0.0f, accel_y = 0.0f;  ///< m/s^2, body frame
  bool valid = false;
};

class Hal {
 public:
  /// Cumulative quadrature ticks, forward positive, per wheel (0 left, 1 right).
  virtual int64_t encoder_ticks(int wheel) = 0;
  virtual ImuSample read_imu() = 0;
  /// Duty in [-1, 1] per wheel; positive drives the robot forward.
  virtual void set_pwm(float left, float right) = 0;
  /// Monotonic time in microseconds.
  virtual int64_t micros() = 0;

 protected:
  // Not deletable through Hal: boards are static objects, and a virtual destructor would pull
  // operator delete (the heap) into the microcontroller build.
  ~Hal() = default;
};

}  // namespace mbot::fw
