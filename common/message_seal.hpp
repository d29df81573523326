// An integrity trailer on the messages our processes publish: LCM has no checksum (UDP's covers
// one datagram on the wire, not a relay, a log copy or a fragment reassembled wrong), so a message
// whose bytes changed on the way but still decodes would be used. Every message Bus::publish sends
// carries 8 bytes after its LCM encoding: the magic "mbc1" and the CRC-32 (zlib's) of the
// encoding. LCM's decoders in every language read the fields and ignore what follows, so course
// tools, lcm-spy and Python read sealed messages as before, and messages without a trailer (the
// course's logs, the MBot's own bridge, a browser) are taken as they are.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace mbot {

inline constexpr size_t kSealSize = 8;

/// Appends the trailer to an encoded message.
void seal(std::vector<uint8_t>& message);

enum class SealCheck {
  kUnsealed,  ///< nothing after the decoded fields: a sender without the trailer
  kIntact,    ///< the trailer is there and the bytes are what was sent
  kBroken,    ///< bytes changed: a wrong checksum or magic, or stray bytes after the fields
};

/// message: the bytes received; decoded: how many of them the type's decoder read (the value
/// decode() returned).
SealCheck check_seal(std::span<const uint8_t> message, size_t decoded);

/// The message without its trailer when it has an intact one, else as it is.
std::span<const uint8_t> unsealed(std::span<const uint8_t> message);

}  // namespace mbot
