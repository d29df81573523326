// Every LCM message type we subscribe to: the generated decoder (its counts bounded, lcmtypes/
// bound_decoders.cmake), then our conversion and validation where the type has one, as
// Bus::subscribe runs them for a process: a message that does not decode, or that the conversion
// refuses with MessageError, is dropped; nothing else may happen. An input is tried two ways:
// as a whole message (hash first: the seeds are the real logs' messages) and as a selector byte
// (which type) and the body without its hash (so that the fuzzer reaches every type at once).
#include <array>
#include <cstring>
#include <mbot_lcm_msgs/all_types.hpp>

#include "common/messages_lcm.hpp"
#include "common/occupancy_grid_lcm.hpp"
#include "forklift/forklift_lcm.hpp"
#include "fuzz/fuzz_input.hpp"
#include "mbot_firmware/firmware_lcm.hpp"
#include "slam/slam_lcm.hpp"

namespace {

using namespace mbot_lcm_msgs;

template <class T>
void convert(const T&) {}  // no conversion of ours: the process uses the fields as they are
void convert(const pose_xyt_t& m) { mbot::from_lcm(m); }
void convert(const odometry_t& m) { mbot::from_lcm(m); }
void convert(const lidar_t& m) { mbot::from_lcm(m); }
void convert(const robot_path_t& m) { mbot::from_lcm(m); }
void convert(const occupancy_grid_t& m) { mbot::grid_from_lcm(m); }
void convert(const slam_mode_t& m) { mbot::slam::from_lcm(m); }
void convert(const slam_status_t& m) { mbot::slam::from_lcm(m); }
void convert(const mbot_imu_t& m) { mbot::fw::from_lcm(m); }
void convert(const mbot_motor_command_t& m) { mbot::fw::from_lcm(m); }
void convert(const forklift_command_t& m) { mbot::forklift::from_lcm(m); }
void convert(const forklift_status_t& m) { mbot::forklift::from_lcm(m); }
void convert(const pallet_detections_t& m) { mbot::forklift::from_lcm(m); }
void convert(const image_t& m) {
  const auto v = mbot::forklift::from_lcm(m);
  if (v.width > 0 && v.height > 0) {  // the view must cover what it claims: touch its last pixel
    volatile uint8_t last = v.data[static_cast<size_t>(v.height - 1) * v.stride + v.width - 1];
    (void)last;
  }
}

template <class T>
void handle(const uint8_t* data, size_t size) {
  T msg{};
  if (msg.decode(data, 0, static_cast<int>(size)) < 0) return;  // counted and dropped
  mbot::fuzz::expect_clean([&] { convert(msg); });              // MessageError: dropped
}

template <class T>
void handle_body(const uint8_t* body, size_t size) {
  std::vector<uint8_t> buf(8 + size);
  const auto hash = static_cast<uint64_t>(T::getHash());
  for (int i = 0; i < 8; ++i) buf[i] = static_cast<uint8_t>(hash >> (56 - 8 * i));
  if (size) std::memcpy(buf.data() + 8, body, size);
  handle<T>(buf.data(), buf.size());
}

template <class... T>
struct Types {
  static void all(const uint8_t* d, size_t n) { (handle<T>(d, n), ...); }
  static void one(size_t which, const uint8_t* d, size_t n) {
    size_t i = 0;
    ((i++ == which % sizeof...(T) ? handle_body<T>(d, n) : void()), ...);
  }
};
using All = WithEveryType<Types>;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > 0x7fffffff) return 0;
  All::all(data, size);
  if (size > 0) All::one(data[0], data + 1, size - 1);
  return 0;
}
