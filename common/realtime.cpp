// Real-time scheduling (realtime.hpp).
#include "common/realtime.hpp"

#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

namespace mbot {

std::string set_realtime_priority(int priority) {
  if (priority <= 0) return "";
  sched_param p{};
  p.sched_priority = priority;
  if (sched_setscheduler(0, SCHED_FIFO, &p) != 0)
    return std::string("SCHED_FIFO refused (") + std::strerror(errno) +
           "): run as root or give the user an rtprio limit";
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
    return std::string("SCHED_FIFO set, but memory not locked (") + std::strerror(errno) + ")";
  return "";
}

}  // namespace mbot
