// JSON as text, for report files: strings that came off the bus (a status message, a state name)
// may hold any bytes, and nlohmann::json throws at dump time on invalid UTF-8. One corrupted
// EXPLORATION_INFO text lost a mission's report.json that way (docs/reliability.md). Invalid
// bytes become U+FFFD instead.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace mbot {

inline std::string json_text(const nlohmann::json& j, int indent = 2) {
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace mbot
