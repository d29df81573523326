// The viewer's side of the bus: every LCM message (live or from a log) in, JSON for the pages out;
// the pages' actions in, LCM messages out. Each message is decoded by its channel's type through
// the components' conversions (the same checks as every other process); one that does not decode
// is counted against its channel, never shown.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "common/bus_lcm.hpp"
#include "viewer/scene.hpp"
#include "viewer/viewer_settings.hpp"
#include "viewer/web_server.hpp"

namespace mbot::viewer {

/// Every channel the viewer shows or publishes on (--channel NAME=OTHER renames them).
const std::initializer_list<const char*>& viewer_channels();

/// A message of one of our types by its fingerprint: the type's name ("pose_xyt_t"), its JSON
/// Schema and, when json is given, the message as JSON (false when it is of none of our types or
/// does not decode).
bool lcm_json(std::span<const uint8_t> data, std::string& type, const char*& schema,
              nlohmann::json* json);

/// What one message turned into: keyed JSON for the pages (key, text) and, for the map, a grid.
struct Shown {
  std::vector<std::pair<std::string, std::string>> keyed;
  std::optional<OccupancyGrid> map;
  int64_t map_utime = 0;
};

/// An LCM message a page asked for, and the acknowledgement that says what was sent.
struct Action {
  std::string channel;
  std::vector<uint8_t> data;
  nlohmann::json ack;  ///< {"type": "ack", "op", "ok", "text"}
};

class Bridge {
 public:
  Bridge(const ChannelNames& names, const ViewerOptions& o) : name_(names), o_(o) {}
  /// One message on channel at now_us (the receiving clock: for rates and ages); rx_ms (the
  /// wall clock at its receipt, 0 = none: a log) goes into what is shown, for the page's latency.
  Shown on_message(const std::string& channel, std::span<const uint8_t> data, int64_t now_us,
                   int64_t rx_ms = 0);
  /// A page's text: {"op": "goal" | "set_pose" | "slam_mode" | "drive" | "forks", ...}. Refused
  /// actions come back with ok false and why; nothing is published for them.
  Action on_action(const std::string& text) const;
  ChannelMonitor& monitor() { return monitor_; }
  /// The latest bus time seen (the poses' utime: ODOMETRY, SLAM_POSE, TRUE_POSE, decoded anyway;
  /// not every message, which would decode each twice), for what the viewer publishes.
  int64_t bus_utime() const { return bus_utime_; }
  int64_t bad_messages() const { return bad_; }

 private:
  void shown(Shown& out, const std::string& key, nlohmann::json j) const;
  void decode(const std::string& channel, std::span<const uint8_t> data, Shown& out);
  void decode_more(const std::string& channel, std::span<const uint8_t> data, Shown& out);
  void decode_rest(const std::string& channel, std::span<const uint8_t> data, Shown& out);

  const ChannelNames& name_;
  const ViewerOptions& o_;
  ChannelMonitor monitor_;
  TruthAligner truth_;
  TruthFrame frame_;
  std::optional<Pose2> slam_pose_;
  int64_t bus_utime_ = 0, last_image_utime_ = 0, bad_ = 0, rx_ms_ = 0;
};

}  // namespace mbot::viewer
