// Our LCM message types by fingerprint: what a message on a channel is, from its first 8 bytes
// (a log's channels surveyed, a wrong type on a channel named).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace mbot {

/// The name of our LCM type whose fingerprint the message starts with ("lidar_t"; types with the
/// same fields share a fingerprint: "odometry_t = pose_xyt_t"), or "an unknown type (fingerprint
/// 0x...)"; "no message" when it is shorter than a fingerprint.
std::string lcm_type_of(std::span<const uint8_t> message);
/// Whether a name lcm_type_of gave is (or includes) type.
bool lcm_type_is(const std::string& names, const std::string& type);
/// The utime field of a message of one of our types; nullopt when its type has none or it does
/// not decode.
std::optional<int64_t> lcm_utime_of(std::span<const uint8_t> message);
/// Adds dt_us to the message's utime (decoded, changed, encoded again); false when its type has
/// no utime or it does not decode (the message is left as it was).
bool lcm_shift_utime(std::vector<uint8_t>& message, int64_t dt_us);

}  // namespace mbot
