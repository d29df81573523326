// Calibration files: the motor calibration (TOML, ./mbot calibrate) and the camera intrinsics
// (YAML by libyaml, ./mbot calibrate camera; and the --intrinsics fx,fy,cx,cy text). The first byte
// picks which.
#include "forklift/tag_detector.hpp"
#include "fuzz/fuzz_input.hpp"
#include "mbot_firmware/calibration.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::span<const uint8_t> body(data + 1, size - 1);
  switch (data[0] % 3) {
    case 0: {
      const auto path = mbot::fuzz::as_file(body, "motor_calibration.toml");
      mbot::fuzz::expect_clean([&] { mbot::fw::load_calibration(path); });
      break;
    }
    case 1: {
      const auto path = mbot::fuzz::as_file(body, "camera.yaml");
      mbot::fuzz::expect_clean([&] { mbot::forklift::load_intrinsics(path); });
      break;
    }
    default: {
      const std::string text(reinterpret_cast<const char*>(body.data()), body.size());
      try {
        mbot::forklift::parse_intrinsics(text);
      } catch (const std::invalid_argument&) {  // its documented refusal
      }
    }
  }
  return 0;
}
