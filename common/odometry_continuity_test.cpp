#include "common/odometry_continuity.hpp"

#include <gtest/gtest.h>

namespace mbot {
namespace {

TEST(OdometryContinuity, ARestartFromZeroContinuesFromTheLastPose) {
  OdometryContinuity c;
  Pose2 out;
  for (int i = 0; i <= 100; ++i)  // 1 s at 0.2 m/s, turning a little
    out = c.on_odometry(i * 10'000, {0.002 * i, 0, 0.001 * i});
  EXPECT_NEAR(out.x, 0.2, 1e-9);
  // the firmware dies and starts again 2.5 s later, at its origin
  out = c.on_odometry(3'500'000, {0, 0, 0});
  EXPECT_EQ(c.restarts(), 1);
  EXPECT_NEAR(out.x, 0.2, 1e-9);
  EXPECT_NEAR(out.theta, 0.1, 1e-9);
  out = c.on_odometry(3'510'000, {0.002, 0, 0});  // then moves on from there, in its heading
  EXPECT_NEAR(out.x, 0.2 + 0.002 * std::cos(0.1), 1e-9);
  EXPECT_NEAR(out.y, 0.002 * std::sin(0.1), 1e-9);
}

TEST(OdometryContinuity, ImplausibleJumpsAreRestartsAndNormalMotionIsNot) {
  OdometryContinuity c;
  c.on_odometry(0, {3, 1, 0.5});
  c.on_odometry(10'000, {3.01, 1, 0.5});
  EXPECT_EQ(c.restarts(), 0);
  // a message lost for 0.4 s while driving at 1 m/s: motion, not a restart
  c.on_odometry(410'000, {3.41, 1, 0.5});
  EXPECT_EQ(c.restarts(), 0);
  // 5 m in 10 ms: a reset (RESET_ODOMETRY while moving)
  const Pose2 out = c.on_odometry(420'000, {-1.5, 0.2, 0});
  EXPECT_EQ(c.restarts(), 1);
  EXPECT_NEAR(out.x, 3.41, 1e-9);
  EXPECT_NEAR(out.theta, 0.5, 1e-9);
  // standing at the origin all along is not a restart
  OdometryContinuity still;
  still.on_odometry(0, {0, 0, 0});
  still.on_odometry(2'000'000, {0, 0, 0});
  EXPECT_EQ(still.restarts(), 0);
}

}  // namespace
}  // namespace mbot

namespace mbot {
namespace {

TEST(OdometryContinuity, ToRawUndoesTheOffset) {
  OdometryContinuity c;
  c.on_odometry(0, {1, 2, 0.3});
  const Pose2 cont = c.on_odometry(1'000'000, {0, 0, 0});  // restarted
  const Pose2 raw = c.to_raw(cont);
  EXPECT_NEAR(raw.x, 0, 1e-9);
  EXPECT_NEAR(raw.y, 0, 1e-9);
  EXPECT_NEAR(raw.theta, 0, 1e-9);
}

}  // namespace
}  // namespace mbot
