#include "mission/mission_report.hpp"

#include <gtest/gtest.h>

namespace mbot::mission {
namespace {

TEST(TaskReport, SaysTheStopLatencyAndItsGapsAndNullWhenNoneWasMeasured) {
  TaskReport r;
  r.task_number = 2;
  r.success = true;
  auto j = report_json(r);
  for (const char* key : {"task", "success", "time_s", "delivered", "collisions", "home_err_m",
                          "placement_err_m", "command_gaps", "stop_latency_s"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(j["command_gaps"].empty());
  EXPECT_TRUE(j["stop_latency_s"].is_null());
  EXPECT_TRUE(j["failure"].is_null());

  r.command_gaps = {{"MBOT_WHEEL_PWM", 40.0, 3.2, 0.47}};
  r.stop_latency_s = 0.47;
  j = report_json(r);
  ASSERT_EQ(j["command_gaps"].size(), 1u);
  EXPECT_EQ(j["command_gaps"][0]["channel"], "MBOT_WHEEL_PWM");
  EXPECT_DOUBLE_EQ(j["stop_latency_s"].get<double>(), 0.47);
}

TEST(ThinnedPath, StaysBoundedOverALongDriveAndKeepsItsEnds) {
  ThinnedPath p(0.02, 100);
  for (int i = 0; i <= 100000; ++i) p.add({i * 0.01, 0, 0});  // 1 km in 1 cm steps
  EXPECT_LT(p.points().size(), 100u);
  EXPECT_GT(p.points().size(), 40u);
  EXPECT_DOUBLE_EQ(p.points().front().x, 0);
  EXPECT_NEAR(p.points().back().x, 1000, 2 * p.step_m());
  for (size_t i = 1; i < p.points().size(); ++i)
    EXPECT_GT(p.points()[i].x, p.points()[i - 1].x);  // in order, no repeats
}

TEST(ThinnedPath, AShortDriveKeepsAPointEveryStep) {
  ThinnedPath p(0.025);
  for (int i = 0; i <= 100; ++i) p.add({0, i * 0.01, 0});
  EXPECT_EQ(p.points().size(), 34u);  // 0, 0.03, ..., 0.99 (each > 0.025 m from the last)
}

}  // namespace
}  // namespace mbot::mission
