// Typed LCM helpers shared by every process: publish, subscribe with checked decoding (a message
// that does not decode, e.g. garbage bytes or the wrong type on a channel, is counted, logged once
// per channel and dropped, never a crash), and reading LCM log files.
#pragma once

#include <spdlog/spdlog.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/message_seal.hpp"

namespace CLI {
class App;
}

namespace mbot {

/// An incoming message that decodes but cannot be used (a non-finite pose, inconsistent array
/// sizes, ...): thrown by the conversions (common/messages_lcm.hpp and the components' *_lcm
/// files). Bus::subscribe counts one that escapes a handler as a bad message, logged once per
/// channel, like an undecodable one.
struct MessageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The flags every process takes: --lcm-url URL, --channel NAME=CHANNEL (repeatable) and, for a
/// lockstep participant, --lockstep NAME.
struct ProcessFlags {
  std::string url, lockstep;
  std::vector<std::string> channel_overrides;
  /// lockstep_help: the meaning of --lockstep for this process ("" = it takes none).
  void add_to(CLI::App& app, const std::string& lockstep_help = "participant name for SIM_ACK");
};

/// A message's LCM encoding (without the trailer).
template <class T>
std::vector<uint8_t> encoded(const T& m) {
  std::vector<uint8_t> b(static_cast<size_t>(m.getEncodedSize()));
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}

/// A message's bytes with the integrity trailer, as Bus::publish sends them.
template <class T>
std::vector<uint8_t> sealed(const T& m) {
  auto b = encoded(m);
  seal(b);
  return b;
}

class Bus {
 public:
  /// url: an LCM provider URL ("" = LCM_DEFAULT_URL or LCM's default).
  explicit Bus(const std::string& url = "");

  /// Sends msg with the integrity trailer (common/message_seal.hpp).
  template <class T>
  void publish(const std::string& channel, const T& msg) {
    publish_raw(channel, sealed(msg));
  }

  /// Calls f(msg) for every message on channel that decodes as T and whose trailer, when it has
  /// one, matches its bytes.
  template <class T>
  void subscribe(const std::string& channel, std::function<void(const T&)> f) {
    auto h = std::make_unique<Handler>();
    h->fn = [this, channel, f = std::move(f)](const lcm::ReceiveBuffer* rb) {
      T msg{};
      const int n = msg.decode(rb->data, 0, rb->data_size);
      if (n < 0) {
        note_bad(channel, T::getTypeName(), rb->data_size);
        return;
      }
      const std::span bytes(static_cast<const uint8_t*>(rb->data), rb->data_size);
      if (check_seal(bytes, static_cast<size_t>(n)) == SealCheck::kBroken) {
        note_bad(channel, "its bytes changed on the way (the checksum of its trailer does not "
                          "match)");
        return;
      }
      try {
        f(msg);
      } catch (const MessageError& e) {
        note_bad(channel, e.what());
      }
    };
    lcm_.subscribe(channel, &Handler::on, h.get());
    handlers_.push_back(std::move(h));
  }

  /// Calls f(channel, bytes, size) for every message on channel, undecoded (a relay).
  void subscribe_raw(const std::string& channel,
                     std::function<void(const std::string&, const uint8_t*, size_t)> f) {
    auto h = std::make_unique<Handler>();
    h->fn_raw = std::move(f);
    lcm_.subscribe(channel, &Handler::on, h.get());
    handlers_.push_back(std::move(h));
  }
  /// Publishes bytes as they are.
  void publish_raw(const std::string& channel, const std::vector<uint8_t>& data) {
    lcm_.publish(channel, data.data(), static_cast<unsigned>(data.size()));
  }

  /// Waits up to timeout_ms for messages and dispatches them. Returns false on a bus error.
  bool handle(int timeout_ms);
  int64_t bad_messages() const { return bad_messages_; }
  lcm::LCM& raw() { return lcm_; }

 private:
  struct Handler {
    std::function<void(const lcm::ReceiveBuffer*)> fn;
    std::function<void(const std::string&, const uint8_t*, size_t)> fn_raw;
    void on(const lcm::ReceiveBuffer* rb, const std::string& channel) {
      if (fn_raw)
        fn_raw(channel, static_cast<const uint8_t*>(rb->data), rb->data_size);
      else
        fn(rb);
    }
  };
  void note_bad(const std::string& channel, const char* type, uint32_t size);
  void note_bad(const std::string& channel, const std::string& why);

  lcm::LCM lcm_;
  std::vector<std::unique_ptr<Handler>> handlers_;
  int64_t bad_messages_ = 0;
  std::set<std::string> warned_;
};

/// One event read from an LCM log file.
struct LogEvent {
  int64_t timestamp;  ///< log event time (logging computer's clock)
  std::string channel;
  std::vector<uint8_t> data;
};

/// Sequential reader over an LCM event log (common/lcm_log.hpp: every length bounded, garbage
/// skipped and counted, a cut-off end said so).
class LogReader {
 public:
  explicit LogReader(const std::string& path);  ///< std::runtime_error when it cannot be opened
  ~LogReader();
  std::optional<LogEvent> next();
  int64_t events_read() const { return n_; }
  /// After next() returned nullopt: "" when the log ended after a whole event, else what ended it
  /// early, prefixed with the file name ("PATH: the record at byte 1234 on LIDAR is cut off ...").
  std::string end_problem() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
  int64_t n_ = 0;
};

/// Decodes an event as T; nullopt when it does not decode (wrong type, truncated, garbage) or
/// its trailer does not match its bytes.
template <class T>
std::optional<T> decode_as(const LogEvent& ev) {
  T msg{};
  const int n = msg.decode(ev.data.data(), 0, static_cast<int>(ev.data.size()));
  if (n < 0 || check_seal(ev.data, static_cast<size_t>(n)) == SealCheck::kBroken)
    return std::nullopt;
  return msg;
}

/// Installs SIGINT/SIGTERM handlers for a process's main loop; returns the flag they set.
const std::atomic<bool>& install_stop_signals();

/// Lockstep: tells the simulator (on `channel`, usually SIM_ACK) that `participant` has finished
/// the work of the tick at utime. Does nothing when participant is empty (not in lockstep).
void publish_ack(Bus& bus, const std::string& channel, int64_t utime,
                 const std::string& participant);

/// Parses "NAME=OTHER" channel overrides from the command line.
std::map<std::string, std::string> parse_channel_overrides(const std::vector<std::string>& args);

/// The channel names one process uses, with its --channel NAME=CHANNEL overrides applied.
/// Construction throws std::invalid_argument for a malformed override or one that names a channel
/// the process does not use (a typo would otherwise be ignored silently).
class ChannelNames {
 public:
  ChannelNames(const std::vector<std::string>& overrides, std::initializer_list<const char*> used);
  /// The channel to use for name; std::logic_error if name is not in the process's list.
  const std::string& operator()(const std::string& name) const;

 private:
  std::map<std::string, std::string> names_;
};

}  // namespace mbot
