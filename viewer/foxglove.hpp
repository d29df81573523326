// The Foxglove WebSocket protocol (foxglove.websocket.v1, JSON encoding), so that Foxglove and
// the tools that speak it connect to the stack directly: every channel on the bus is advertised
// (the first time a message of one of our types arrives on it) with its type's JSON Schema;
// a client subscribes to the channels it wants and gets their messages as binary frames
// (opcode 1, subscription id, receive time in ns, the message as JSON). This class is the
// protocol's state for every client (no sockets: the viewer's WebServer carries the bytes).
// Reference: github.com/foxglove/ws-protocol, docs/spec.md.
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace mbot::viewer {

class FoxgloveSession {
 public:
  static constexpr const char* kSubprotocol = "foxglove.websocket.v1";

  /// The serverInfo op a client gets first.
  std::string server_info(const std::string& name) const;
  /// The advertise op of every channel so far (for a client that just connected), or "" if none.
  std::string advertise_all() const;
  /// A message arrived on topic: its channel id, and the advertise op to send every client when
  /// the topic is new (nullopt otherwise).
  std::pair<int, std::optional<std::string>> channel(const std::string& topic,
                                                     const std::string& schema_name,
                                                     const std::string& schema);
  /// A client's text (subscribe, unsubscribe): "" or a status op to send back (a warning or
  /// an error naming what was wrong).
  std::string on_client_text(int client, const std::string& text);
  void on_client_closed(int client);
  /// Whether any client subscribes to the channel (so the message is worth converting).
  bool subscribed(int channel_id) const;
  struct Frame {
    int client = 0, subscription = 0;
    std::string bytes;  ///< the binary message data frame
  };
  /// The message's frames, one per subscription to the channel.
  std::vector<Frame> frames(int channel_id, uint64_t timestamp_ns, const std::string& json) const;
  /// Opcode 1, subscription id and timestamp little-endian, then the payload.
  static std::string message_data(uint32_t subscription, uint64_t timestamp_ns,
                                  const std::string& payload);

 private:
  struct Channel {
    int id;
    std::string topic, schema_name, schema;
  };
  static nlohmann::json advertised(const Channel& c);
  std::map<std::string, Channel> by_topic_;
  std::map<int, std::string> topic_of_;
  /// client -> subscription id -> channel id
  std::map<int, std::map<int, int>> subs_;
  int next_channel_ = 1;
};

}  // namespace mbot::viewer
