// Real-time scheduling (realtime.hpp).
#include "common/realtime.hpp"

#include <sched.h>
#include <sys/mman.h>
#include <sys/timerfd.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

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

namespace {
timespec to_timespec(double s) {
  timespec t{};
  t.tv_sec = static_cast<time_t>(std::floor(s));
  t.tv_nsec = static_cast<long>((s - std::floor(s)) * 1e9);
  return t;
}
}  // namespace

PeriodicTimer::PeriodicTimer() : fd_(timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC)) {
  if (fd_ < 0) throw std::runtime_error(std::string("timerfd_create: ") + std::strerror(errno));
}

PeriodicTimer::~PeriodicTimer() { ::close(fd_); }

void PeriodicTimer::arm(double first_s, double period_s) {
  if (!(period_s > 0) || !(first_s >= 0))
    throw std::invalid_argument("PeriodicTimer: the period must be > 0 and the start >= 0");
  itimerspec t{};
  t.it_interval = to_timespec(period_s);
  t.it_value = to_timespec(std::max(first_s, 1e-9));  // zero would disarm it
  if (timerfd_settime(fd_, 0, &t, nullptr) != 0)
    throw std::runtime_error(std::string("timerfd_settime: ") + std::strerror(errno));
  armed_ = true;
}

void PeriodicTimer::disarm() {
  itimerspec t{};
  timerfd_settime(fd_, 0, &t, nullptr);
  expirations();  // what had passed is forgotten
  armed_ = false;
}

uint64_t PeriodicTimer::expirations() {
  uint64_t n = 0;
  if (::read(fd_, &n, sizeof n) != static_cast<ssize_t>(sizeof n)) return 0;
  return n;
}

}  // namespace mbot
