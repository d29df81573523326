// ModeAsk: SLAM_MODE asked again until SLAM's status shows the task's mode.
#include "slam/mode_ask.hpp"

#include <gtest/gtest.h>

namespace mbot::slam {
namespace {

constexpr int64_t kS = 1'000'000;

TEST(ModeAsk, AsksAtTheFirstTickAndNotAgainOnceSlamSaysTheMode) {
  ModeAsk ask(Mode::kLocalization, false);
  EXPECT_TRUE(ask.due(10 * kS));
  EXPECT_FALSE(ask.due(10 * kS + kS / 2));
  ask.on_status(Mode::kLocalization, false);
  EXPECT_TRUE(ask.confirmed());
  EXPECT_FALSE(ask.due(20 * kS));
  EXPECT_EQ(ask.resends(), 0);
}

TEST(ModeAsk, AsksAgainASecondApartWhileSlamStaysInAnotherMode) {
  ModeAsk ask(Mode::kLocalization, false, 3, 1.0);
  ASSERT_TRUE(ask.due(0));
  ask.on_status(Mode::kFull, false);  // the profile's mode: the request was lost
  EXPECT_FALSE(ask.due(kS - 1));
  EXPECT_TRUE(ask.due(kS));
  EXPECT_EQ(ask.resends(), 1);
  EXPECT_FALSE(ask.due(kS + kS / 2));
  EXPECT_TRUE(ask.due(2 * kS));
  EXPECT_TRUE(ask.due(3 * kS));
  EXPECT_FALSE(ask.due(10 * kS));  // bounded: 3 times again, then SLAM's own log says why
  EXPECT_EQ(ask.resends(), 3);
  ask.on_status(Mode::kLocalization, false);
  EXPECT_TRUE(ask.confirmed());
}

TEST(ModeAsk, AGlobalStartIsConfirmedOnlyByAGlobalStatus) {
  ModeAsk ask(Mode::kLocalization, true);
  ASSERT_TRUE(ask.due(0));
  ask.on_status(Mode::kLocalization, false);  // localizing, but not from hypotheses
  EXPECT_FALSE(ask.confirmed());
  ask.on_status(Mode::kLocalization, true);
  EXPECT_TRUE(ask.confirmed());
}

TEST(ModeAsk, ASlamThatLeavesTheModeIsAskedAgain) {
  ModeAsk ask(Mode::kLocalization, true, 2, 1.0);
  ASSERT_TRUE(ask.due(0));
  ask.on_status(Mode::kLocalization, true);
  ASSERT_TRUE(ask.confirmed());
  ask.on_status(Mode::kLocalization, false);  // resumed from its checkpoint: still the mode
  EXPECT_TRUE(ask.confirmed());
  ask.on_status(Mode::kFull, false);  // restarted in its profile's mode
  EXPECT_FALSE(ask.confirmed());
  EXPECT_EQ(ask.losses(), 1);
  EXPECT_TRUE(ask.due(50 * kS));  // at once, then a second apart, bounded again
  EXPECT_EQ(ask.resends(), 0);
  EXPECT_TRUE(ask.due(51 * kS));
  EXPECT_TRUE(ask.due(52 * kS));
  EXPECT_FALSE(ask.due(53 * kS));
  ask.on_status(Mode::kLocalization, true);
  EXPECT_TRUE(ask.confirmed());
}

TEST(ModeAsk, AStatusBeforeTheFirstRequestConfirmsNothing) {
  ModeAsk ask(Mode::kFull, false);
  ask.on_status(Mode::kFull, false);
  EXPECT_FALSE(ask.confirmed());
  EXPECT_TRUE(ask.due(0));
  ask.on_status(Mode::kFull, false);
  EXPECT_TRUE(ask.confirmed());
}

}  // namespace
}  // namespace mbot::slam
