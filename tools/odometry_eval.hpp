// Replays the raw MBOT_ENCODERS and MBOT_IMU of a real log through the firmware's odometry core
// (encoder-only and fused) and compares both, and the log's own ODOMETRY, with TRUE_POSE.
#pragma once
#include <string>
namespace mbot::tools {
/// Returns the process exit code (0: fused beats both encoder-only and the log's odometry).
int run_odometry_eval(const std::string& log, const std::string& json_path,
                      const std::string& png_dir);
}  // namespace mbot::tools
