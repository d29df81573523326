// The integrity trailer (see message_seal.hpp).
#include "common/message_seal.hpp"

#include <zlib.h>

#include <algorithm>
#include <array>

namespace mbot {

namespace {
constexpr std::array<uint8_t, 4> kMagic{'m', 'b', 'c', '1'};

uint32_t crc_of(std::span<const uint8_t> bytes) {
  uLong crc = crc32(0L, Z_NULL, 0);
  // zlib takes a uInt length: feed a large message in pieces
  for (size_t at = 0; at < bytes.size();) {
    const size_t n = std::min<size_t>(bytes.size() - at, 1u << 30);
    crc = crc32(crc, bytes.data() + at, static_cast<uInt>(n));
    at += n;
  }
  return static_cast<uint32_t>(crc);
}

bool trailer_matches(std::span<const uint8_t> body, std::span<const uint8_t> trailer) {
  if (!std::equal(kMagic.begin(), kMagic.end(), trailer.begin())) return false;
  const uint32_t crc = crc_of(body);
  for (int i = 0; i < 4; ++i)
    if (trailer[size_t(4 + i)] != static_cast<uint8_t>(crc >> (24 - 8 * i))) return false;
  return true;
}
}  // namespace

void seal(std::vector<uint8_t>& message) {
  const uint32_t crc = crc_of(message);
  message.insert(message.end(), kMagic.begin(), kMagic.end());
  for (int i = 0; i < 4; ++i) message.push_back(static_cast<uint8_t>(crc >> (24 - 8 * i)));
}

SealCheck check_seal(std::span<const uint8_t> message, size_t decoded) {
  if (decoded > message.size()) return SealCheck::kBroken;
  const size_t extra = message.size() - decoded;
  if (extra == 0) return SealCheck::kUnsealed;
  if (extra != kSealSize) return SealCheck::kBroken;
  return trailer_matches(message.first(decoded), message.subspan(decoded)) ? SealCheck::kIntact
                                                                           : SealCheck::kBroken;
}

std::span<const uint8_t> unsealed(std::span<const uint8_t> message) {
  if (message.size() < kSealSize) return message;
  const size_t body = message.size() - kSealSize;
  return trailer_matches(message.first(body), message.subspan(body)) ? message.first(body)
                                                                     : message;
}

}  // namespace mbot
