// The fault injector's decisions, without the bus: which messages of a relayed channel are
// dropped, delayed, duplicated, reordered, corrupted or re-stamped (one kind of fault per run,
// seeded), and the lockstep bookkeeping that keeps a simulation in step while they are: who must
// acknowledge what before the injector acknowledges a tick (faults/fault_injector_main.cpp is the
// process; docs/reliability.md the design).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace mbot::faults {

enum class FaultKind { kNone, kDrop, kDelay, kDuplicate, kReorder, kCorrupt, kClockOffset };

/// One kind of fault on a set of channels.
struct FaultSpec {
  FaultKind kind = FaultKind::kNone;
  std::vector<std::string> channels;  ///< empty: every channel the injector may fault ("all")
  double probability = 0;             ///< drop, duplicate, reorder, corrupt: per message
  double delay_s = 0, jitter_s = 0;   ///< delay: mean, and the half-width of its uniform spread
  double offset_s = 0;                ///< clock offset: added to every message's utime
};

/// "none" | "drop:CHANNELS:P" | "delay:CHANNELS:MEAN_S:JITTER_S" | "duplicate:CHANNELS:P" |
/// "reorder:CHANNELS:P" | "corrupt:CHANNELS:P" | "offset:CHANNELS:SECONDS", CHANNELS being "all"
/// or NAME[,NAME...]. std::invalid_argument saying what is wrong.
FaultSpec parse_fault(const std::string& text);
std::string describe(const FaultSpec& f);

struct Message {
  std::string channel;
  std::vector<uint8_t> data;
  std::optional<int64_t> utime;  ///< decoded by the caller; nullopt when the type has none
};

/// A message to publish now.
struct Outgoing {
  Message msg;
  int64_t shift_us = 0;  ///< to add to its utime before it is published (clock offset)
  bool corrupted = false;
  bool original = false;  ///< the message that just came in, now and unchanged
  /// The utime its receivers will see (and acknowledge in lockstep); nullopt when corrupted.
  std::optional<int64_t> seen_utime() const;
};

struct ChannelCounts {
  int64_t in = 0, out = 0, dropped = 0, delayed = 0, duplicated = 0, reordered = 0, corrupted = 0,
          shifted = 0;
};

class Injector {
 public:
  /// faultable: the channels "all" means (the others only pass through); no fault before
  /// start_us of simulated time (so that every process starts on clean messages).
  Injector(FaultSpec spec, std::set<std::string> faultable, uint64_t seed, int64_t start_us);
  /// A message arrived at simulated time now_us: what to publish now, in order.
  std::vector<Outgoing> on_message(Message m, int64_t now_us);
  /// The simulated time is now now_us: the held messages now due, in order.
  std::vector<Outgoing> on_time(int64_t now_us);
  const std::map<std::string, ChannelCounts>& counts() const { return counts_; }
  const FaultSpec& spec() const { return spec_; }
  bool faulted(const std::string& channel) const;

 private:
  struct Held {
    int64_t due_us;
    uint64_t seq;
    Outgoing out;
  };
  /// Each channel draws from its own stream (the seed and the channel's name): what happens to
  /// a channel's messages does not depend on how they interleave with other senders' messages,
  /// which the network does not fix.
  std::mt19937_64& rng_for(const std::string& channel);
  static bool chance(std::mt19937_64& rng, double p);
  void count_out(std::vector<Outgoing>& outs);

  FaultSpec spec_;
  std::set<std::string> faultable_;
  uint64_t seed_;
  std::map<std::string, std::mt19937_64> rngs_;
  int64_t start_us_;
  uint64_t seq_ = 0;
  std::vector<Held> delayed_;                 // by (due, seq)
  std::map<std::string, int64_t> last_due_;   // delay keeps each channel's order
  std::map<std::string, Held> reorder_held_;  // one message per channel waiting to be overtaken
  std::map<std::string, ChannelCounts> counts_;
};

/// Lockstep bookkeeping of a relay between the simulator and its participants. A tick is done
/// (the relay may acknowledge it) when every participant acknowledged it and every message the
/// relay delivered out of turn (delayed, duplicated, re-stamped) was acknowledged by the
/// participants it triggers. A trigger the relay withholds is acknowledged by the relay for them.
class AckLedger {
 public:
  explicit AckLedger(std::set<std::string> participants);
  /// A tick at utime began (a repeat of the current tick changes nothing).
  void begin_tick(int64_t utime);
  int64_t tick() const { return tick_; }
  /// One more acknowledgement (participant, utime) to wait for.
  void expect(const std::string& participant, int64_t utime);
  void on_ack(const std::string& participant, int64_t utime);
  bool complete() const;
  bool expecting() const { return !expected_.empty(); }
  /// Who has not acknowledged the tick, and the out-of-turn acknowledgements still missing.
  std::string missing() const;
  /// Stops waiting for the out-of-turn acknowledgements (a receiver that ignored its message).
  void give_up_expected() { expected_.clear(); }

 private:
  std::set<std::string> participants_, acked_;
  std::map<std::pair<std::string, int64_t>, int> expected_;
  int64_t tick_ = -1;
};

}  // namespace mbot::faults
