// The square demo's judge (square_demo.hpp) under a lockstep resend: the simulator sends a tick
// again while a participant is slow to acknowledge it, and the report must be the one of the
// run without the resend.
#include "motion_controller/square_demo.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace mbot::control {
namespace {

std::string read(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// 10 s of ticks at 100 Hz: the path goes out at 2 s, the robot moves (commands) until 3 s along
// its first side, and its odometry reaches the path's end at 5 s. resend: every tick comes twice,
// the repeat after the tick's odometry and command, as the simulator resends it.
void run(SquareDemo& d, bool resend) {
  for (int64_t t = 0; t <= 10'000'000 && !d.done(); t += 10'000) {
    const double s = t * 1e-6;
    const double x = s >= 2.0 ? 0.1 * (std::min(s, 3.0) - 2) : 0;
    const Pose2 at = s >= 5.0 ? d.path().back() : Pose2{x, 0, 0};
    const bool moving = s >= 2.0 && s < 3.0;
    for (int copy = 0; copy < (resend ? 2 : 1); ++copy) {
      d.on_tick(t);
      d.on_truth({t, at});
      d.on_odometry({t, at});
      if (t >= 2'000'000) d.on_path_confirmed();
      d.on_motor_command(t, moving ? 0.1 : 0.0, 0.0);
    }
  }
}

TEST(SquareDemo, AResentTickIsJudgedOnceAndSampledOnce) {
  SquareDemo once(1, 1.0), twice(1, 1.0);
  run(once, false);
  run(twice, true);
  ASSERT_TRUE(once.done());
  ASSERT_TRUE(twice.done());
  EXPECT_EQ(once.now_us(), twice.now_us());  // the same tick: not one earlier on a repeat
  EXPECT_DOUBLE_EQ(once.elapsed_s(), twice.elapsed_s());
  const auto dir = std::filesystem::temp_directory_path() / "square_demo_test";
  const sim::World w;
  once.write((dir / "once").string(), w);
  twice.write((dir / "twice").string(), w);
  EXPECT_EQ(read((dir / "once/report.json").string()), read((dir / "twice/report.json").string()));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace mbot::control
