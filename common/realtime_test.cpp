// The periodic timer: its deadlines pass while nobody looks, and are counted.
#include "common/realtime.hpp"

#include <gtest/gtest.h>
#include <poll.h>

#include <chrono>
#include <thread>

namespace mbot {
namespace {

TEST(PeriodicTimer, CountsTheDeadlinesThatPassed) {
  PeriodicTimer t;
  EXPECT_FALSE(t.armed());
  EXPECT_EQ(t.expirations(), 0u);  // disarmed: never due, never blocks
  t.arm(0.001, 0.002);
  EXPECT_TRUE(t.armed());
  pollfd p{t.fd(), POLLIN, 0};
  ASSERT_EQ(::poll(&p, 1, 1000), 1);  // the first deadline wakes a poll
  std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_GE(t.expirations(), 5u);  // 1 ms + 10 ms: at least the first and four more
  t.disarm();
  EXPECT_FALSE(t.armed());
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_EQ(t.expirations(), 0u);
}

TEST(PeriodicTimer, RefusesANonPositivePeriod) {
  PeriodicTimer t;
  EXPECT_THROW(t.arm(0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(t.arm(-1.0, 0.01), std::invalid_argument);
}

}  // namespace
}  // namespace mbot
