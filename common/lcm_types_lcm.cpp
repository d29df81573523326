// Fingerprints of every generated type (see lcm_types_lcm.hpp).
#include "common/lcm_types_lcm.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <mbot_lcm_msgs/all_types.hpp>

namespace mbot {

namespace {
template <class... T>
struct NameOf {
  /// Every type with this fingerprint: LCM's hash covers the fields, not the type's name, so
  /// types with the same fields (pose_xyt_t and odometry_t) share one.
  static std::string of(uint64_t hash) {
    std::string names;
    ((static_cast<uint64_t>(T::getHash()) == hash
          ? (names += (names.empty() ? "" : " = ") + std::string(T::getTypeName()), 0)
          : 0),
     ...);
    return names;
  }
};
}  // namespace

std::string lcm_type_of(std::span<const uint8_t> m) {
  if (m.size() < 8) return "no message";
  uint64_t h = 0;
  for (int i = 0; i < 8; ++i) h = h << 8 | m[i];
  const auto names = mbot_lcm_msgs::WithEveryType<NameOf>::of(h);
  return !names.empty() ? names : fmt::format("an unknown type (fingerprint 0x{:016x})", h);
}

bool lcm_type_is(const std::string& names, const std::string& type) {
  size_t at = 0;
  while (at <= names.size()) {
    const size_t end = std::min(names.find(" = ", at), names.size());
    if (names.compare(at, end - at, type) == 0) return true;
    at = end + 3;
  }
  return false;
}

}  // namespace mbot
