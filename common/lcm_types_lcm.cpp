// Fingerprints of every generated type (see lcm_types_lcm.hpp).
#include "common/lcm_types_lcm.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <mbot_lcm_msgs/all_types.hpp>

#include "common/message_seal.hpp"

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
/// The first of our types with the message's fingerprint that has a utime: decode, read or
/// change it, encode.
template <class... T>
struct UtimeOf {
  static bool visit(std::span<const uint8_t> m, int64_t* utime, std::vector<uint8_t>* shift,
                    int64_t dt) {
    uint64_t h = 0;
    for (int i = 0; i < 8; ++i) h = h << 8 | m[i];
    bool done = false;
    ((!done && static_cast<uint64_t>(T::getHash()) == h && (done = one<T>(m, utime, shift, dt))),
     ...);
    return done;
  }
  template <class U>
  static bool one(std::span<const uint8_t> m, int64_t* utime, std::vector<uint8_t>* shift,
                  int64_t dt) {
    if constexpr (requires(U u) { u.utime = int64_t{}; }) {
      U msg{};
      const int n = msg.decode(m.data(), 0, static_cast<int>(m.size()));
      if (n < 0) return false;
      if (utime) *utime = msg.utime;
      if (shift) {
        msg.utime += dt;
        std::vector<uint8_t> out(static_cast<size_t>(msg.getEncodedSize()));
        if (msg.encode(out.data(), 0, static_cast<int>(out.size())) < 0) return false;
        if (check_seal(m, static_cast<size_t>(n)) == SealCheck::kIntact) seal(out);  // as it came
        *shift = std::move(out);
      }
      return true;
    } else {
      return false;
    }
  }
};

}  // namespace

std::optional<int64_t> lcm_utime_of(std::span<const uint8_t> m) {
  int64_t t = 0;
  if (m.size() < 8 || !mbot_lcm_msgs::WithEveryType<UtimeOf>::visit(m, &t, nullptr, 0))
    return std::nullopt;
  return t;
}

bool lcm_shift_utime(std::vector<uint8_t>& m, int64_t dt_us) {
  std::vector<uint8_t> out;
  if (m.size() < 8 || !mbot_lcm_msgs::WithEveryType<UtimeOf>::visit(m, nullptr, &out, dt_us))
    return false;
  m = std::move(out);
  return true;
}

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
