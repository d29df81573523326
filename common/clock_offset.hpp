// A sender's clock against the receiver's, online: the board stamps ODOMETRY on its clock, the
// host stamps camera frames and scans on its own, and a process that pairs them (the mission
// places a tag seen in a frame with the odometry of the frame's stamp; SLAM and the controller
// carry a SLAM pose forward with odometry) puts things where they are not when the two disagree:
// a board 0.2 s ahead made every pallet seen while turning land 0.1 m off (./mbot eval faults
// --task 2, clock_offset). The replay aligns a whole log afterwards (common/clock_align.hpp);
// this does it as the messages come.
//
// Each sample is a message's stamp minus the receiver's clock when it arrived: the sender's
// offset minus the message's latency. One-way stamps cannot tell a sender behind from a slow
// link, so only what is certain is corrected: a stamp from the future (the median sample above
// `deadband_s`) is a sender ahead by that much. A sender behind, and latency, are left as they
// are. No clock of its own: the caller gives both times.
#pragma once

#include <cstdint>
#include <deque>
#include <utility>

namespace mbot {

struct ClockOffsetOptions {
  double window_s = 1.0;  ///< the samples of this much of the receiver's time decide
  int min_samples = 5;    ///< fewer in the window: the estimate stays where it is
  /// Medians within this of the estimate (and ahead by less than it) are taken as latency and
  /// the receiver's clock resolution, not an offset: the estimate moves only by more.
  double deadband_s = 0.02;
  /// An offset that grows is applied at most this fast (seconds per second of the sender's
  /// time; below 1), so restamped times never go back; one that shrinks is applied at once.
  double slew = 0.5;
};

class ClockOffset {
 public:
  explicit ClockOffset(ClockOffsetOptions o = {});

  /// A message stamped sender_utime arrived when the receiver's clock read receiver_utime.
  void on_arrival(int64_t sender_utime, int64_t receiver_utime);
  /// sender_utime on the receiver's clock. Call with the stream's stamps in order (each call
  /// moves the slewed offset on); the results increase strictly when the stamps do.
  int64_t to_receiver(int64_t sender_utime);

  /// The sender's clock ahead of the receiver's by this much (us; 0: nothing corrected).
  int64_t estimate_us() const { return estimate_us_; }
  /// How many times the estimate moved.
  int changes() const { return changes_; }

 private:
  ClockOffsetOptions o_;
  std::deque<std::pair<int64_t, int64_t>> samples_;  ///< (receiver clock, stamp - receiver clock)
  int64_t estimate_us_ = 0, applied_us_ = 0;
  bool have_last_ = false;
  int64_t last_sender_ = 0;
  int changes_ = 0;
};

}  // namespace mbot
