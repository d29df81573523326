// Real-time scheduling for the loops that stand for hardware timing (the wheel loop on the host,
// the simulated board): SCHED_FIFO at a priority and the process's memory locked, where the
// system allows it (root, or an rtprio limit); otherwise the reason, and nothing changes.
#pragma once

#include <string>

namespace mbot {

/// priority 1..99; 0 does nothing and returns "". Returns "" on success, else why not.
std::string set_realtime_priority(int priority);

}  // namespace mbot
