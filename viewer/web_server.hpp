// The viewer's HTTP and WebSocket server (civetweb, Debian libcivetweb-dev; docs/viewer.md says
// why this library). It serves the page's files from one directory and keeps a WebSocket per open
// page. civetweb calls us on its own worker threads; this class turns those calls into events the
// owner drains on its own thread (poll), and writes to the pages on one sender thread, so a slow
// page never stalls the caller. Each page has two queues:
//   - ordered messages (the map and its changes, acknowledgements), sent in order, never dropped:
//     a page more than max_queued_bytes behind is disconnected (it reconnects and starts over);
//   - keyed messages (the latest pose, scan, particles, ...): a new message replaces an unsent one
//     with the same key, so a slow page gets the newest state, not a backlog.
// A second WebSocket endpoint, /foxglove (subprotocol foxglove.websocket.v1), serves Foxglove
// clients: their events say so, and they get only what is sent to them by id or send_foxglove.
// Safety: binds to 127.0.0.1 unless told otherwise; with a token, every request (page, file or
// WebSocket) must carry ?token=TOKEN or it is refused with 403.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace mbot::viewer {

struct ServerOptions {
  std::string bind = "127.0.0.1";  ///< the address to listen on ("0.0.0.0": every interface)
  int port = 8765;                 ///< 0: any free port (port() says which)
  std::string root;                ///< the directory of the page's files
  std::string token;               ///< "" = none required
  size_t max_queued_bytes = 64u << 20;
};

struct ServerEvent {
  enum class Kind { kOpen, kMessage, kClose } kind = Kind::kMessage;
  int client = 0;
  std::string text;       ///< kMessage: the page's text frame
  bool foxglove = false;  ///< a Foxglove client (on /foxglove), not a page (on /ws)
};

class WebServer {
 public:
  /// Starts listening; std::runtime_error when it cannot (port in use, bad address, no root).
  explicit WebServer(const ServerOptions& o);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  /// The port it listens on.
  int port() const;
  /// What happened since the last call (opens, messages, closes), in order.
  std::vector<ServerEvent> poll();
  /// Queues an ordered text message for one client (client < 0: every open page); kind labels
  /// its bytes in bytes_by_kind().
  void send(int client, std::string text, const std::string& kind = "other");
  /// Queues an ordered text message for every Foxglove client.
  void send_foxglove(std::string text);
  /// Queues a keyed message for every open page, replacing an unsent one with the same key.
  void publish(const std::string& key, std::string text);
  /// Queues a keyed binary message for one client (replacing an unsent one with the same key).
  void publish_binary(int client, const std::string& key, std::string bytes);
  int clients() const;
  /// Pages disconnected for falling max_queued_bytes behind.
  int64_t dropped_clients() const;
  /// Bytes written to pages so far.
  int64_t bytes_sent() const;
  /// Bytes written so far by kind: a keyed message's key up to its first ':' ("pose:SLAM_POSE":
  /// "pose"), an ordered one's kind.
  std::map<std::string, int64_t> bytes_by_kind() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

/// Whether a request's query string ("a=1&token=abc") carries token (always true for "").
bool token_matches(const char* query_string, const std::string& token);

}  // namespace mbot::viewer
