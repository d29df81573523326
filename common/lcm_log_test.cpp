#include "common/lcm_log.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace mbot {
namespace {

void put32(std::string& s, uint32_t v) {
  for (int i = 3; i >= 0; --i) s.push_back(static_cast<char>(v >> (8 * i)));
}
void put64(std::string& s, uint64_t v) {
  put32(s, static_cast<uint32_t>(v >> 32));
  put32(s, static_cast<uint32_t>(v));
}
std::string record(int64_t n, int64_t t, const std::string& chan, const std::string& data) {
  std::string s;
  put32(s, LcmLogParser::kSync);
  put64(s, static_cast<uint64_t>(n));
  put64(s, static_cast<uint64_t>(t));
  put32(s, static_cast<uint32_t>(chan.size()));
  put32(s, static_cast<uint32_t>(data.size()));
  return s + chan + data;
}

struct Parsed {
  std::vector<LogRecord> records;
  std::string end_problem;
  uint64_t skipped = 0;
};
Parsed parse(const std::string& bytes) {
  std::istringstream in(bytes);
  LcmLogParser p(in, bytes.size());
  Parsed out;
  while (auto r = p.next()) out.records.push_back(*r);
  out.end_problem = p.end_problem();
  out.skipped = p.skipped_bytes();
  return out;
}

TEST(LcmLog, ReadsWholeRecords) {
  const auto p = parse(record(0, 100, "LIDAR", "abc") + record(1, 200, "ODOMETRY", ""));
  ASSERT_EQ(p.records.size(), 2u);
  EXPECT_EQ(p.records[0].channel, "LIDAR");
  EXPECT_EQ(p.records[0].timestamp, 100);
  EXPECT_EQ(std::string(p.records[0].data.begin(), p.records[0].data.end()), "abc");
  EXPECT_EQ(p.records[1].eventnum, 1);
  EXPECT_TRUE(p.records[1].data.empty());
  EXPECT_EQ(p.end_problem, "");
  EXPECT_EQ(p.skipped, 0u);
}

TEST(LcmLog, EmptyFileIsAnEmptyLog) {
  const auto p = parse("");
  EXPECT_TRUE(p.records.empty());
  EXPECT_EQ(p.end_problem, "");
}

TEST(LcmLog, CutDataIsReportedWithItsChannel) {
  const std::string whole = record(0, 1, "A", "xyz") + record(1, 2, "LIDAR", std::string(100, 'd'));
  const auto p = parse(whole.substr(0, whole.size() - 40));
  ASSERT_EQ(p.records.size(), 1u);
  EXPECT_NE(p.end_problem.find("on LIDAR is cut off: 60 of 100 data bytes"), std::string::npos)
      << p.end_problem;
}

TEST(LcmLog, CutHeaderIsReported) {
  const std::string whole = record(0, 1, "A", "xyz") + record(1, 2, "B", "q");
  const auto p = parse(whole.substr(0, record(0, 1, "A", "xyz").size() + 10));
  ASSERT_EQ(p.records.size(), 1u);
  EXPECT_NE(p.end_problem.find("header at byte 32 is cut off (10 of 28 bytes)"), std::string::npos)
      << p.end_problem;
}

TEST(LcmLog, GarbageBetweenRecordsIsSkippedAndCounted) {
  const auto p =
      parse("junk!" + record(0, 1, "A", "1") + std::string(7, '\xED') + record(1, 2, "B", "2"));
  ASSERT_EQ(p.records.size(), 2u);
  EXPECT_EQ(p.records[1].channel, "B");
  EXPECT_EQ(p.skipped, 12u);
  EXPECT_EQ(p.end_problem, "");
}

TEST(LcmLog, ImpossibleLengthsAreNotAllocatedButSkipped) {
  std::string bad;
  put32(bad, LcmLogParser::kSync);
  put64(bad, 0);
  put64(bad, 0);
  put32(bad, 5);
  put32(bad, 0x7fffffff);  // 2 GB of data claimed by a 28-byte header
  const auto p = parse(bad + "CHANN" + record(1, 2, "B", "2"));
  ASSERT_EQ(p.records.size(), 1u);
  EXPECT_EQ(p.records[0].channel, "B");
  EXPECT_EQ(p.end_problem, "");

  std::string neg;
  put32(neg, LcmLogParser::kSync);
  put64(neg, 0);
  put64(neg, 0);
  put32(neg, 0xffffffff);  // channel length -1
  put32(neg, 4);
  const auto q = parse(neg);
  EXPECT_TRUE(q.records.empty());
  EXPECT_NE(q.end_problem.find("impossible lengths (channel -1, data 4)"), std::string::npos)
      << q.end_problem;
}

TEST(LcmLog, TrailingBytesAreReported) {
  const auto p = parse(record(0, 1, "A", "1") + "xy");
  ASSERT_EQ(p.records.size(), 1u);
  EXPECT_EQ(p.end_problem, "2 bytes after the last whole record are not a record");
}

TEST(LcmLog, RealCourseLogReadsToTheEndWithoutProblems) {
  const std::string path =
      std::string(MBOT_SHARED_DIR) + "/data/botlab/logs/sweep_convex_10mx10m_5cm.log";
  std::ifstream in(path, std::ios::binary);
  ASSERT_TRUE(in) << path;
  in.seekg(0, std::ios::end);
  const auto size = static_cast<uint64_t>(in.tellg());
  in.seekg(0);
  LcmLogParser p(in, size);
  int64_t n = 0, last = -1;
  bool ordered = true;
  while (auto r = p.next()) {
    ++n;
    ordered = ordered && r->eventnum > last;
    last = r->eventnum;
  }
  EXPECT_GT(n, 1000);
  EXPECT_TRUE(ordered);
  EXPECT_EQ(p.end_problem(), "");
  EXPECT_EQ(p.skipped_bytes(), 0u);
}

}  // namespace
}  // namespace mbot
