// LCM log surveys (see log_survey_lcm.hpp).
#include "common/log_survey_lcm.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "common/lcm_types_lcm.hpp"

namespace mbot {

std::string ChannelSurvey::main_type() const {
  auto best = std::max_element(types.begin(), types.end(),
                               [](const auto& a, const auto& b) { return a.second < b.second; });
  return best == types.end() ? "" : best->first;
}

void LogSurvey::add(const std::string& channel, std::span<const uint8_t> data) {
  auto& c = channels_[channel];
  ++c.events;
  ++c.types[lcm_type_of(data)];
}

std::string LogSurvey::summary() const {
  std::vector<std::string> parts;
  for (const auto& [name, c] : channels_)
    parts.push_back(fmt::format("{} ({}, {})", name, c.main_type(), c.events));
  return parts.empty() ? "none" : fmt::format("{}", fmt::join(parts, ", "));
}

std::vector<std::string> LogSurvey::problems(const std::vector<ChannelExpectation>& expected,
                                             const std::set<std::string>& taken) const {
  std::vector<std::string> out;
  for (const auto& e : expected) {
    auto it = channels_.find(e.channel);
    if (it != channels_.end()) {
      const auto& c = it->second;
      int64_t good = 0;
      for (const auto& [t, n] : c.types)
        if (lcm_type_is(t, e.type)) good += n;
      if (good == 0)
        out.push_back(fmt::format("the {} messages on {} are {}, not {}: not used as {}", c.events,
                                  e.channel, c.main_type(), e.type, e.role));
      else if (good < c.events)
        out.push_back(fmt::format("{} of the {} messages on {} are not {} (skipped)",
                                  c.events - good, c.events, e.channel, e.type));
      continue;
    }
    std::vector<std::string> carriers;
    for (const auto& [name, c] : channels_)
      for (const auto& [t, n] : c.types)
        if (!taken.count(name))
          if (lcm_type_is(t, e.type) && n * 2 > c.events) carriers.push_back(name);
    std::string s = fmt::format("no {} messages: the log has no channel {}", e.role, e.channel);
    if (!carriers.empty())
      s += fmt::format("; {} {} {} (replay it with --channel {}={})", fmt::join(carriers, " and "),
                       carriers.size() > 1 ? "carry" : "carries", e.type, e.role, carriers.front());
    if (!e.when_missing.empty()) s += "; " + e.when_missing;
    out.push_back(s);
  }
  return out;
}

}  // namespace mbot
