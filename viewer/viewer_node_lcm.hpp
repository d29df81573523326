// The viewer between the bus (or a log) and the pages: ViewerNode serves them (the map and its
// changes, the channel table, the pages' actions, the Foxglove clients), LogPlayer plays a log
// into it.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "viewer/foxglove.hpp"
#include "viewer/viewer_lcm.hpp"

namespace mbot::viewer {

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
