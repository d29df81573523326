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

}  // namespace
}  // namespace mbot::mission
