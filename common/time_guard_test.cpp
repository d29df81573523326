#include "common/time_guard.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

namespace mbot {
namespace {

TEST(TimeGuard, OneWildTimestampDoesNotMoveTheClock) {
  TimeGuard g;
  for (int64_t t = 0; t <= 1'000'000; t += 10'000) EXPECT_TRUE(g.accept(t));
  EXPECT_FALSE(g.accept(2'522'015'793'177'000'000));  // a corrupted utime
  EXPECT_FALSE(g.accept(std::numeric_limits<int64_t>::min()));
  EXPECT_TRUE(g.accept(1'010'000));
  EXPECT_EQ(g.last(), 1'010'000);
  EXPECT_EQ(g.refused(), 2);
  EXPECT_TRUE(g.accept(1'000'000));  // a little back (a reordered message) is still a time
}

TEST(TimeGuard, AClockThatReallyJumpedIsFollowedAfterThreeAgreeingTimes) {
  TimeGuard g;
  EXPECT_TRUE(g.accept(100'000'000));
  EXPECT_FALSE(g.accept(5'000));  // a restarted simulator
  EXPECT_FALSE(g.accept(15'000));
  EXPECT_TRUE(g.accept(25'000));
  EXPECT_EQ(g.last(), 25'000);
  EXPECT_EQ(g.refused(), 2);
  EXPECT_TRUE(g.accept(35'000));
}

TEST(TimeGuard, ScatteredBadTimesNeverAgree) {
  TimeGuard g;
  EXPECT_TRUE(g.accept(0));
  EXPECT_FALSE(g.accept(9'000'000'000));
  EXPECT_FALSE(g.accept(-7'000'000'000));
  EXPECT_FALSE(g.accept(9'000'000'000));
  EXPECT_EQ(g.last(), 0);
}

}  // namespace
}  // namespace mbot
