// A warning that may come once per message (a corrupted stamp, a non-finite command) logged the
// first few times and then once in every thousand with its count, so that a flood of bad input
// (./mbot eval faults: 10% of every channel corrupted gave 28,000 lines) cannot drown the log.
#pragma once

#include <spdlog/spdlog.h>

#include <cstdint>
#include <string>

namespace mbot {

class WarnLimiter {
 public:
  explicit WarnLimiter(int64_t first = 3, int64_t every = 1000) : first_(first), every_(every) {}
  /// Logs "what" (the 1st..first-th time, then every every-th time with the count).
  void warn(const std::string& what) {
    ++n_;
    if (n_ <= first_)
      spdlog::warn("{}{}", what, n_ == first_ ? " (further ones are counted)" : "");
    else if (n_ % every_ == 0)
      spdlog::warn("{} ({} so far)", what, n_);
  }
  int64_t count() const { return n_; }

 private:
  int64_t first_, every_, n_ = 0;
};

}  // namespace mbot
