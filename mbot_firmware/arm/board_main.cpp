// Board entry for the Cortex-M0+ build: a HAL over memory-mapped registers would sit here; this
// one reads encoder counters and writes PWM compare values at fixed addresses provided by the
// linker (weak defaults), runs the control loop at a fixed rate, and never allocates.
#include <cstdint>

#include "mbot_firmware/core/firmware.hpp"

extern "C" {
// Any heap use fails the link (see CMakeLists: --wrap=malloc without a __wrap_malloc).
void* __wrap_malloc(unsigned);
void __wrap_free(void*);
}

namespace {
volatile int32_t g_encoder[2];  // written by the quadrature PIO/interrupt
volatile float g_gyro_z;        // written by the IMU driver
volatile float g_pwm[2];        // read by the PWM peripheral driver
volatile uint32_t g_micros;     // system timer
volatile float g_cmd_v, g_cmd_w;
volatile uint32_t g_cmd_stamp;

class BoardHal final : public mbot::fw::Hal {
 public:
  int64_t encoder_ticks(int wheel) override { return g_encoder[wheel]; }
  mbot::fw::ImuSample read_imu() override {
    mbot::fw::ImuSample s;
    s.gyro_z = g_gyro_z;
    s.valid = true;
    return s;
  }
  void set_pwm(float l, float r) override {
    g_pwm[0] = l;
    g_pwm[1] = r;
  }
  int64_t micros() override { return g_micros; }
};

BoardHal g_hal;
mbot::fw::Firmware g_firmware;  // static storage: configured once, no heap
}  // namespace

int main() {
  uint32_t last_cmd = 0, next_tick = 0;
  for (;;) {
    if (g_cmd_stamp != last_cmd) {
      last_cmd = g_cmd_stamp;
      g_firmware.set_command(g_cmd_v, g_cmd_w, g_micros);
    }
    if (static_cast<int32_t>(g_micros - next_tick) >= 0) {
      next_tick += 10000;  // 100 Hz
      g_firmware.run_once(g_hal);
    }
  }
}
