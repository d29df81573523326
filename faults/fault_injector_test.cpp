#include "faults/fault_injector.hpp"

#include <gtest/gtest.h>

namespace mbot::faults {
namespace {

Message msg(const std::string& ch, int64_t utime, uint8_t tag = 0) {
  return {ch, std::vector<uint8_t>(16, tag), utime};
}

TEST(ParseFault, ReadsEveryKindAndRefusesNonsense) {
  EXPECT_EQ(parse_fault("none").kind, FaultKind::kNone);
  const auto d = parse_fault("drop:LIDAR:0.3");
  EXPECT_EQ(d.kind, FaultKind::kDrop);
  EXPECT_EQ(d.channels, std::vector<std::string>{"LIDAR"});
  EXPECT_DOUBLE_EQ(d.probability, 0.3);
  const auto all = parse_fault("drop:all:0.1");
  EXPECT_TRUE(all.channels.empty());
  const auto del = parse_fault("delay:ODOMETRY,LIDAR:0.1:0.05");
  EXPECT_EQ(del.channels.size(), 2u);
  EXPECT_DOUBLE_EQ(del.delay_s, 0.1);
  EXPECT_DOUBLE_EQ(del.jitter_s, 0.05);
  EXPECT_DOUBLE_EQ(parse_fault("offset:ODOMETRY:0.2").offset_s, 0.2);
  for (const char* bad :
       {"", "drop", "drop:LIDAR", "drop:LIDAR:1.5", "drop:LIDAR:nan", "drop::0.1", "drop:A,,B:0.1",
        "delay:A:0.1", "delay:A:0.1:0.2", "explode:A:1", "none:x", "corrupt:A:0.1x"})
    EXPECT_THROW(parse_fault(bad), std::invalid_argument) << bad;
}

TEST(Injector, RefusesAChannelItDoesNotRelay) {
  EXPECT_THROW(Injector(parse_fault("drop:NOPE:0.5"), {"LIDAR"}, 1, 0), std::invalid_argument);
}

TEST(Injector, DropsAboutTheShareAskedOnlyOnItsChannelsAndNotBeforeTheStart) {
  Injector inj(parse_fault("drop:LIDAR:0.3"), {"LIDAR", "ODOMETRY"}, 7, 1'000'000);
  int lidar_out = 0, odom_out = 0;
  for (int i = 0; i < 100; ++i)
    lidar_out += static_cast<int>(inj.on_message(msg("LIDAR", i), 0).size());
  EXPECT_EQ(lidar_out, 100);  // before the start: nothing faulted
  lidar_out = 0;
  for (int i = 0; i < 10000; ++i) {
    const auto o = inj.on_message(msg("LIDAR", i), 2'000'000);
    lidar_out += static_cast<int>(o.size());
    if (!o.empty()) {
      EXPECT_TRUE(o[0].original);
    }
    odom_out += static_cast<int>(inj.on_message(msg("ODOMETRY", i), 2'000'000).size());
  }
  EXPECT_NEAR(lidar_out, 7000, 200);
  EXPECT_EQ(odom_out, 10000);
  EXPECT_EQ(inj.counts().at("LIDAR").dropped, 10100 - 100 - lidar_out);
}

TEST(Injector, AChannelsFaultsDoNotDependOnHowOtherChannelsInterleave) {
  // two senders' messages reach the relay in an order the network chooses: a seeded run repeats
  // only when each channel's faults depend on that channel's messages alone
  const auto spec = parse_fault("corrupt:all:0.3");
  Injector alone(spec, {"LIDAR", "ODOMETRY"}, 3, 0), mixed(spec, {"LIDAR", "ODOMETRY"}, 3, 0);
  for (int i = 0; i < 200; ++i) {
    for (int k = 0; k < i % 3; ++k) mixed.on_message(msg("ODOMETRY", i), 0);
    const auto a = alone.on_message(msg("LIDAR", i, 9), 0);
    const auto b = mixed.on_message(msg("LIDAR", i, 9), 0);
    ASSERT_EQ(a.size(), 1u);
    ASSERT_EQ(b.size(), 1u);
    EXPECT_EQ(a[0].msg.data, b[0].msg.data) << "message " << i;
  }
  EXPECT_GT(alone.counts().at("LIDAR").corrupted, 30);
}

TEST(Injector, DropAllSparesWhatItMayNotFault) {
  Injector inj(parse_fault("drop:all:1"), {"LIDAR"}, 1, 0);
  EXPECT_TRUE(inj.on_message(msg("LIDAR", 1), 0).empty());
  EXPECT_EQ(inj.on_message(msg("TRUE_POSE", 1), 0).size(), 1u);
}

TEST(Injector, SameSeedSameDecisions) {
  auto run = [](uint64_t seed) {
    Injector inj(parse_fault("drop:all:0.5"), {"A"}, seed, 0);
    std::vector<int> kept;
    for (int i = 0; i < 200; ++i)
      kept.push_back(static_cast<int>(inj.on_message(msg("A", i), 0).size()));
    return kept;
  };
  EXPECT_EQ(run(3), run(3));
  EXPECT_NE(run(3), run(4));
}

TEST(Injector, DelaysWithinTheSpreadAndKeepsEachChannelsOrder) {
  Injector inj(parse_fault("delay:A:0.1:0.05"), {"A"}, 1, 0);
  std::vector<std::pair<int64_t, int64_t>> seen;  // (sent utime, released at)
  for (int64_t t = 0; t <= 3'000'000; t += 10'000) {
    for (const auto& o : inj.on_time(t)) seen.push_back({*o.msg.utime, t});
    if (t < 2'000'000)
      for (const auto& o : inj.on_message(msg("A", t), t)) seen.push_back({*o.msg.utime, t});
  }
  ASSERT_EQ(seen.size(), 200u);
  for (size_t i = 0; i < seen.size(); ++i) {
    const int64_t lag = seen[i].second - seen[i].first;
    EXPECT_GE(lag, 50'000);
    EXPECT_LE(lag, 160'000);  // 150 ms at most, and the order kept can add a tick
    if (i > 0) {
      EXPECT_GT(seen[i].first, seen[i - 1].first);
    }
  }
}

TEST(Injector, DuplicatesReordersCorruptsAndRestamps) {
  {
    Injector inj(parse_fault("duplicate:A:1"), {"A"}, 1, 0);
    const auto o = inj.on_message(msg("A", 5), 0);
    ASSERT_EQ(o.size(), 2u);
    EXPECT_TRUE(o[0].original);
    EXPECT_FALSE(o[1].original);
    EXPECT_EQ(o[1].seen_utime(), 5);
  }
  {
    Injector inj(parse_fault("reorder:A:1"), {"A"}, 1, 0);
    EXPECT_TRUE(inj.on_message(msg("A", 1), 0).empty());  // held
    const auto o = inj.on_message(msg("A", 2), 10'000);   // overtaken by the next
    ASSERT_EQ(o.size(), 2u);
    EXPECT_EQ(*o[0].msg.utime, 2);
    EXPECT_EQ(*o[1].msg.utime, 1);
    EXPECT_TRUE(inj.on_message(msg("A", 3), 20'000).empty());  // held again
    EXPECT_TRUE(inj.on_time(400'000).empty());
    EXPECT_EQ(inj.on_time(520'000).size(), 1u);  // nothing overtook it: it goes on late
  }
  {
    Injector inj(parse_fault("corrupt:A:1"), {"A"}, 1, 0);
    const auto o = inj.on_message(msg("A", 1, 0), 0);
    ASSERT_EQ(o.size(), 1u);
    EXPECT_TRUE(o[0].corrupted);
    EXPECT_FALSE(o[0].seen_utime());
    int changed = 0;
    for (auto b : o[0].msg.data) changed += b != 0;
    EXPECT_GE(changed, 1);
    EXPECT_LE(changed, 4);
  }
  {
    Injector inj(parse_fault("offset:A:0.2"), {"A"}, 1, 0);
    const auto o = inj.on_message(msg("A", 1'000'000), 0);
    ASSERT_EQ(o.size(), 1u);
    EXPECT_EQ(o[0].shift_us, 200'000);
    EXPECT_EQ(o[0].seen_utime(), 1'200'000);
    EXPECT_FALSE(o[0].original);
  }
}

TEST(AckLedger, ATickIsDoneWhenEveryoneAndEverythingOutOfTurnIsAcknowledged) {
  AckLedger l({"firmware", "slam"});
  EXPECT_FALSE(l.complete());
  l.begin_tick(100);
  l.on_ack("firmware", 100);
  EXPECT_FALSE(l.complete());
  l.on_ack("slam", 90);  // an older tick's: not this one
  EXPECT_FALSE(l.complete());
  l.on_ack("slam", 100);
  EXPECT_TRUE(l.complete());
  l.expect("slam", 40);  // a delayed message of t=40 delivered now
  EXPECT_FALSE(l.complete());
  EXPECT_NE(l.missing().find("slam x1 for t=40"), std::string::npos);
  l.on_ack("slam", 40);
  EXPECT_TRUE(l.complete());
  l.begin_tick(100);  // a repeat changes nothing
  EXPECT_TRUE(l.complete());
  l.begin_tick(110);
  EXPECT_FALSE(l.complete());
  EXPECT_EQ(l.missing(), "firmware, slam");
  l.expect("slam", 50);
  l.give_up_expected();
  EXPECT_FALSE(l.expecting());
}

}  // namespace
}  // namespace mbot::faults
