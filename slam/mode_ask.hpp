// Asking SLAM for the task's mode over a bus that may lose messages.
#pragma once

#include <cstdint>

#include "slam/slam_node.hpp"

namespace mbot::slam {

/// A client (the mission) puts SLAM in its mode with one SLAM_MODE at its first tick; a lost
/// request (or a lost answer) would leave SLAM in its profile's mode and the client waiting for
/// it. So the request is due again until a SLAM_STATUS shows the mode, `resend_after_s` apart and
/// at most `max_resends` times (a SLAM that refuses the request says why in its own log). A
/// SLAM that shows another mode after it had shown this one (restarted without its checkpoint:
/// in its profile's mode) is asked again the same way (`losses()` counts it). No clock of its
/// own: the caller's ticks.
class ModeAsk {
 public:
  /// The mode asked for, and whether from global hypotheses (SlamNode::Start::kGlobal).
  ModeAsk(Mode mode, bool global, int max_resends = 10, double resend_after_s = 1.0)
      : mode_(mode),
        global_(global),
        max_resends_(max_resends),
        resend_after_us_(static_cast<int64_t>(resend_after_s * 1e6)) {}

  /// Whether to send the request at this tick: the first tick, then again when due.
  bool due(int64_t utime) {
    if (confirmed_) return false;
    if (!sent_ || (resends_ < max_resends_ && utime - sent_utime_ >= resend_after_us_)) {
      resends_ += sent_ ? 1 : 0;
      sent_ = true;
      sent_utime_ = utime;
      return true;
    }
    return false;
  }
  /// A SLAM_STATUS: its mode and whether it started from global hypotheses (once confirmed,
  /// only the mode counts: a SLAM resumed from its checkpoint goes on from a pose).
  void on_status(Mode mode, bool global) {
    if (confirmed_ && mode != mode_) {  // SLAM left the mode: ask again from the start
      confirmed_ = sent_ = false;
      resends_ = 0;
      ++losses_;
    } else if (sent_ && mode == mode_ && global == global_) {
      confirmed_ = true;
    }
  }
  bool confirmed() const { return confirmed_; }
  int resends() const { return resends_; }
  int max_resends() const { return max_resends_; }
  int losses() const { return losses_; }

 private:
  Mode mode_;
  bool global_;
  int max_resends_;
  int64_t resend_after_us_;
  bool sent_ = false, confirmed_ = false;
  int64_t sent_utime_ = 0;
  int resends_ = 0, losses_ = 0;
};

}  // namespace mbot::slam
