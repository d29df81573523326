// What an LCM log holds, channel by channel (count, message type by fingerprint), and what a
// replay that expects certain channels and types will not find in it, said in sentences that name
// the fix where one exists (--channel NAME=OTHER, a flag). A log from another robot or course year
// is then reported, not replayed silently into a wrong trajectory.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <span>
#include <string>
#include <vector>

namespace mbot {

struct ChannelSurvey {
  int64_t events = 0;
  std::map<std::string, int64_t> types;  ///< type name (lcm_type_of) -> messages
  std::string main_type() const;         ///< the most frequent
};

/// One channel a replay reads: its role (LIDAR), the channel it is read from (after overrides),
/// the type it must be, and what to offer when it is missing ("" = nothing).
struct ChannelExpectation {
  std::string role, channel, type;
  std::string when_missing;
};

class LogSurvey {
 public:
  void add(const std::string& channel, std::span<const uint8_t> data);
  const std::map<std::string, ChannelSurvey>& channels() const { return channels_; }
  /// One sentence per expectation the log does not meet; a missing channel's type is looked for
  /// on the other channels, except those in `taken` (read for something else).
  std::vector<std::string> problems(const std::vector<ChannelExpectation>& expected,
                                    const std::set<std::string>& taken = {}) const;
  /// "LIDAR (lidar_t, 512), ODOMETRY (odometry_t, 2400), ..."
  std::string summary() const;

 private:
  std::map<std::string, ChannelSurvey> channels_;
};

}  // namespace mbot
