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
#include "viewer/foxglove.hpp"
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
  /// The latest bus time seen (a message's utime), for what the viewer publishes.
  int64_t bus_utime() const { return bus_utime_; }
  int64_t bad_messages() const { return bad_; }

 private:
  void shown(Shown& out, const std::string& key, nlohmann::json j) const;
  void decode(const std::string& channel, std::span<const uint8_t> data, Shown& out);
  void decode_more(const std::string& channel, std::span<const uint8_t> data, Shown& out);

  const ChannelNames& name_;
  const ViewerOptions& o_;
  ChannelMonitor monitor_;
  TruthAligner truth_;
  TruthFrame frame_;
  std::optional<Pose2> slam_pose_;
  int64_t bus_utime_ = 0, last_image_utime_ = 0, bad_ = 0, rx_ms_ = 0;
};

/// The viewer's state between the bus (or a log) and the pages: messages in, the pages served
/// (a page that opens gets the whole map, then its changes; the channel table at its period),
/// the pages' actions out. Times are passed in (the bus's receiving clock, or a log's).
class ViewerNode {
 public:
  /// source: "live" or the log file's name (then actions other than playback are refused).
  ViewerNode(const ViewerOptions& o, const ChannelNames& names, WebServer& server,
             std::string source);
  void on_message(const std::string& channel, std::span<const uint8_t> data, int64_t now_us,
                  int64_t rx_ms = 0);
  /// Serves the pages: their opens and actions, the map's changes and the channel table when due.
  /// Returns the actions to publish; playback requests go to on_playback.
  std::vector<Action> serve(int64_t now_us);
  /// A log's playback asks: {"op": "playback", "action": "play" | "pause" | "seek" | "speed", ...}
  std::function<nlohmann::json(const nlohmann::json&)> on_playback;
  /// Forgets everything shown (a seek backwards replays the log from its start); pages are told.
  void reset();
  Bridge& bridge() { return *bridge_; }

 private:
  void on_page(const ServerEvent& e, std::vector<Action>& out);
  void on_foxglove(const ServerEvent& e);
  void to_foxglove(const std::string& channel, std::span<const uint8_t> data);

  const ViewerOptions& o_;
  const ChannelNames& names_;
  WebServer& server_;
  std::string source_;
  std::unique_ptr<Bridge> bridge_;
  MapChanges map_;
  FoxgloveSession foxglove_;
  std::optional<OccupancyGrid> latest_map_;
  int64_t latest_map_utime_ = 0, last_map_us_ = 0, last_channels_us_ = 0;
  bool map_pending_ = false;
  int64_t map_messages_ = 0;
};

/// A log played into a ViewerNode: play, pause, seek, speed (the page's time slider). The whole
/// log is read at the start (at most max_bytes of messages); a seek backwards replays it from the
/// start up to the new time without sending the steps in between.
class LogPlayer {
 public:
  static constexpr uint64_t kMaxBytes = uint64_t{2} << 30;
  LogPlayer(const std::string& path, ViewerNode& node);
  /// Advances by wall seconds and delivers the events up to the new position.
  void step(double wall_s);
  /// {"op": "playback", "action": "play" | "pause" | "seek" (with "t_s") | "speed" (with "speed")}
  nlohmann::json control(const nlohmann::json& j);
  nlohmann::json state() const { return clock_.state(); }
  size_t events() const { return events_.size(); }
  /// What LogReader said about the log's end ("" when it ended after a whole event).
  const std::string& end_problem() const { return end_problem_; }

 private:
  void deliver_to(int64_t t_us);

  ViewerNode& node_;
  std::string end_problem_;  ///< before events_: read_log fills it
  std::vector<LogEvent> events_;
  PlaybackClock clock_{0, 0};
  size_t next_ = 0;
};

}  // namespace mbot::viewer
