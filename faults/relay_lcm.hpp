// The fault injector's side of the bus: messages published on CHANNEL_RAW (the publishers run
// with --channel CHANNEL=CHANNEL_RAW) are republished on CHANNEL through an Injector, and in
// lockstep the relay is a participant that acknowledges a tick only when what it delivered has
// been handled (fault_injector.hpp: AckLedger).
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

#include "common/bus_lcm.hpp"
#include "faults/fault_injector.hpp"

namespace mbot::faults {

struct RelayOptions {
  std::string fault = "none";        ///< parse_fault's syntax
  std::vector<std::string> relay;    ///< channels relayed from CHANNEL + raw_suffix
  std::vector<std::string> protect;  ///< relayed, never faulted (the simulator's truth)
  std::string raw_suffix = "_RAW";
  std::string clock = "MBOT_TIMESYNC";    ///< a relayed channel whose utime is the time
  std::vector<std::string> participants;  ///< the simulator's other lockstep participants
  std::vector<std::string> triggers;      ///< CHANNEL=NAME[,NAME]: who acknowledges its messages
  uint64_t seed = 1;
  double start_after_s = 1.0;  ///< no faults before this simulated time
  double ack_timeout_s = 2.0;  ///< wall time to wait for an out-of-turn acknowledgement
  std::string report;          ///< JSON of the counts, written at exit
};

class Relay {
 public:
  /// lockstep: the relay's own participant name ("" = not in lockstep). Throws
  /// std::invalid_argument for a bad fault or trigger.
  Relay(Bus& bus, const RelayOptions& o, const std::string& lockstep);
  /// Call after every bus.handle(): gives up on out-of-turn acknowledgements that are overdue.
  void poll(double wall_s);
  void write_report(const std::string& path) const;
  int64_t dropped() const;
  std::string summary() const;

 private:
  void on_raw(const std::string& channel, const uint8_t* data, size_t size);
  void send(const Outgoing& o);
  void try_ack();

  Bus& bus_;
  RelayOptions o_;
  std::string lockstep_;
  Injector injector_;
  AckLedger ledger_;
  std::map<std::string, std::vector<std::string>> triggers_;
  std::map<std::string, std::string> raw_to_channel_;
  int64_t now_us_ = 0;
  bool acked_ = false;
  double expect_since_ = -1, wall_s_ = 0;
  int64_t timeouts_ = 0, impersonated_ = 0;
};

}  // namespace mbot::faults
