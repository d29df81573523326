// The forklift's one conversion per message type: FORKLIFT_COMMAND in, FORKLIFT_STATUS out.
#pragma once

#include <mbot_lcm_msgs/forklift_command_t.hpp>
#include <mbot_lcm_msgs/forklift_status_t.hpp>

#include "forklift/forklift.hpp"

namespace mbot::forklift {
/// Throws MessageError for a non-finite height or speed.
ForkliftCommand from_lcm(const mbot_lcm_msgs::forklift_command_t& m);
mbot_lcm_msgs::forklift_command_t to_lcm(const ForkliftCommand& c, int64_t utime);
mbot_lcm_msgs::forklift_status_t to_lcm(const ForkliftStatus& s, int64_t utime);
/// FORKLIFT_STATUS read back (a mission): the heights, motion, load, sync and fault (not the
/// per-servo states). Throws MessageError for a non-finite height or load.
ForkliftStatus from_lcm(const mbot_lcm_msgs::forklift_status_t& m);
}  // namespace mbot::forklift

#include <mbot_lcm_msgs/image_t.hpp>
#include <mbot_lcm_msgs/mbot_apriltag_array_t.hpp>
#include <mbot_lcm_msgs/pallet_detections_t.hpp>

#include "forklift/pallet_detector.hpp"

namespace mbot::forklift {

constexpr int32_t kPixelGray8 = 1;

/// A checked view of an image_t's pixels (8-bit gray). Throws MessageError for an unknown
/// pixel format, a size outside 1..8192, a stride below the width or data of the wrong size.
struct GrayView {
  int width = 0, height = 0, stride = 0;
  const uint8_t* data = nullptr;
};
GrayView from_lcm(const mbot_lcm_msgs::image_t& m);
mbot_lcm_msgs::image_t to_lcm_image(const std::vector<uint8_t>& gray, int width, int height,
                                    int64_t utime, int exposure_us);
/// The course's MBOT_APRILTAG_ARRAY: tag poses in the camera frame, quaternion [qx, qy, qz, qw].
mbot_lcm_msgs::mbot_apriltag_array_t to_lcm(const std::vector<TagDetection>& tags, int64_t utime);
/// PALLET_DETECTIONS: each observation with its track in the map frame when given, and the tags
/// used with their corners in the image.
mbot_lcm_msgs::pallet_detections_t to_lcm(const FrameResult& r,
                                          const std::vector<const TrackedPallet*>& tracks,
                                          int64_t utime);
/// PALLET_DETECTIONS read back (a mission): the robot-frame observations, and the tags each
/// was seen by (IDs only). Throws MessageError for a count that does not match or a non-finite
/// pose.
FrameResult from_lcm(const mbot_lcm_msgs::pallet_detections_t& m);

}  // namespace mbot::forklift
