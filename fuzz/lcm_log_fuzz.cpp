// LCM log files, as the replays read them: the log reader (common/lcm_log.hpp), then the SLAM
// replay's reading of the course's channels (slam/log_source_lcm.hpp: decoders, the channel
// survey and the clock alignment included).
#include "fuzz/fuzz_input.hpp"
#include "slam/log_source_lcm.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = mbot::fuzz::as_file({data, size}, "in.log");
  const mbot::ChannelNames names(
      {}, {"LIDAR", "MBOT_ENCODERS", "MBOT_IMU", "ODOMETRY", "SLAM_POSE", "TRUE_POSE"});
  mbot::fuzz::expect_clean([&] { mbot::slam::read_lcm_log(path, names); });
  return 0;
}
