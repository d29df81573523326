// The mission monitor's report survives what the bus hands it: a status text with bytes that are
// not UTF-8 (a corrupted EXPLORATION_INFO; the faults evaluation's `corrupt` run lost its
// report.json to one) is written with U+FFFD in their place.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "planning/mission.hpp"

namespace mbot::planning {
namespace {

TEST(MissionRecord, WritesItsReportWhateverBytesAMessageHeld) {
  const sim::World world = sim::default_world();
  MissionRecord rec(world);
  rec.on_time(1'000'000);
  rec.on_message(1.0, std::string("frontier \x91\xff reached"));
  rec.on_message(2.0, "plain text");
  const auto dir = std::filesystem::temp_directory_path() / "mission_report_test";
  std::filesystem::create_directories(dir);
  ASSERT_NO_THROW(rec.write(dir.string(), MissionOptions{}, "", 1.0));
  std::ifstream f(dir / "report.json");
  const auto j = nlohmann::json::parse(f);  // valid JSON, valid UTF-8
  ASSERT_EQ(j["messages"].size(), 2u);
  EXPECT_EQ(j["messages"][0].get<std::string>(), "1.0: frontier \xEF\xBF\xBD\xEF\xBF\xBD reached");
  EXPECT_EQ(j["messages"][1].get<std::string>(), "2.0: plain text");
  EXPECT_FALSE(j["success"].get<bool>());
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace mbot::planning
