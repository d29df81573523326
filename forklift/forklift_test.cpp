#include "forklift/forklift.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "forklift/fork_mechanics.hpp"

namespace mbot::forklift {
namespace {

// A forklift on emulated XL-320s: the driver at its rate, the servos and forks at 1 kHz.
struct Rig {
  explicit Rig(const std::string& design = "rack_pinion") {
    opt.design = geo.design = design;
    add_servos(servos, geo);
    mech = std::make_unique<ForkMechanics>(servos, geo);
  }
  void run(double seconds, double payload_kg = 0.0) {
    const double dt = 1.0 / opt.update_hz;
    for (double t = 0; t < seconds - 1e-9; t += dt) {
      lift->update(dt);
      for (int k = 0; k < 20; ++k) mech->step(dt / 20, payload_kg);
      max_tilt = std::max(max_tilt, std::abs(mech->tilt_deg()));
    }
  }
  bool start() {
    lift = std::make_unique<Forklift>(bus, opt);
    return lift->start();
  }
  ForkGeometry geo;
  ForkliftOptions opt;
  xl320::ServoBus servos;
  LoopbackTransport wire{servos};
  DynamixelBus bus{wire, BusOptions{}};
  std::unique_ptr<ForkMechanics> mech;
  std::unique_ptr<Forklift> lift;
  double max_tilt = 0.0;
};

TEST(Forklift, LiftsToNamedHeightsInBothDesigns) {
  for (const char* design : {"rack_pinion", "gantry"}) {
    Rig rig(design);
    ASSERT_TRUE(rig.start()) << rig.lift->status().error;
    rig.lift->command({"carry", 0, 0});
    rig.run(2.0);
    EXPECT_NEAR(rig.mech->height_mm(), rig.opt.carry_mm, 0.6) << design;
    EXPECT_NEAR(rig.lift->status().height_mm, rig.opt.carry_mm, 0.6) << design;
    EXPECT_FALSE(rig.lift->status().moving) << design;
    rig.lift->command({"stack", 0, 0});
    rig.run(4.0);
    EXPECT_NEAR(rig.mech->height_mm(), rig.opt.stack_mm, 0.6) << design;
    rig.lift->command({"down", 0, 0});
    rig.run(4.0);
    EXPECT_NEAR(rig.mech->height_mm(), 0.0, 0.6) << design;
    EXPECT_LT(rig.max_tilt, 1.5) << design;
    EXPECT_FALSE(rig.lift->status().fault) << rig.lift->status().error;
  }
}

TEST(Forklift, FollowsTheCommandedSpeed) {
  Rig rig;
  ASSERT_TRUE(rig.start());
  rig.lift->command({"", 100.0, 20.0});
  rig.run(2.0);
  // 2 s at 20 mm/s: 40 mm, give or take a cycle.
  EXPECT_NEAR(rig.mech->height_mm(), 40.0, 1.5);
  EXPECT_TRUE(rig.lift->status().moving);
}

TEST(Forklift, DetectsAndCorrectsServosOutOfSyncWithinHalfASecond) {
  // The report: "the two motors could sometimes go out of sync, causing the forks to move at
  // an angle". One servo suddenly runs at 30% of its speed (a binding rack) while lifting fast.
  for (bool correct : {true, false}) {
    Rig rig;
    rig.opt.sync_correction = correct;
    ASSERT_TRUE(rig.start());
    rig.lift->command({"stack", 0, 150.0});
    rig.run(0.2);
    rig.servos.find(2)->set_speed_scale(0.3);
    const double dt = 1.0 / rig.opt.update_hz;
    double detected_at = -1, corrected_at = -1, worst = 0;
    for (double t = 0; t < 1.0; t += dt) {
      const auto& st = rig.lift->update(dt);
      for (int k = 0; k < 20; ++k) rig.mech->step(dt / 20, 0.0);
      const double err = std::abs(rig.mech->side_height_mm(0) - rig.mech->side_height_mm(1));
      worst = std::max(worst, err);
      if (detected_at < 0 && st.out_of_sync) detected_at = t;
      if (detected_at >= 0 && corrected_at < 0 && !st.out_of_sync) corrected_at = t;
    }
    std::printf("sync correction %s: detected %.2f s, corrected %.2f s, worst %.1f mm\n",
                correct ? "on" : "off", detected_at, corrected_at, worst);
    if (correct) {
      ASSERT_GE(detected_at, 0.0);
      ASSERT_GE(corrected_at, 0.0) << "never back in sync";
      EXPECT_LE(corrected_at - detected_at, 0.5);
      EXPECT_LT(worst, 2 * rig.opt.sync_tolerance_mm + 1.0);
      EXPECT_GE(rig.lift->status().sync_corrections, 1);
    } else {
      EXPECT_GT(worst, 10.0) << "without correction the sides drift apart (the report's failure)";
    }
  }
}

TEST(Forklift, CompensatesForkSagWhenCalibrated) {
  Rig rig;
  rig.opt.sag_mm_per_n = rig.geo.sag_mm_per_n;
  ASSERT_TRUE(rig.start());
  rig.lift->command({"stack", 0, 0});
  const double payload = 0.12;
  rig.run(6.0, payload);
  EXPECT_NEAR(rig.mech->tip_height_mm(payload), rig.opt.stack_mm, 1.5);
  EXPECT_GT(rig.lift->status().lifted_n, 1.0);
  // Without compensation the tips sit a sag lower.
  Rig soft;
  ASSERT_TRUE(soft.start());
  soft.lift->command({"stack", 0, 0});
  soft.run(6.0, payload);
  EXPECT_LT(soft.mech->tip_height_mm(payload), soft.opt.stack_mm - 2.5);
}

// The force the forks report is the servos' torque: the empty carriage's weight reads as a load
// (0.04 kg: 0.39 N), so a lift is judged by what it adds to the empty reading (mission/).
TEST(Forklift, EmptyForksReadTheirCarriagesWeightAndAPalletAddsItsOwn) {
  Rig rig;
  ASSERT_TRUE(rig.start());
  rig.lift->command({"carry", 0, 0});
  rig.run(2.0);
  const double empty = rig.lift->status().lifted_n;
  EXPECT_NEAR(empty, rig.geo.carriage_mass_kg * 9.81, 0.03);
  rig.run(2.0, 0.10);  // a pallet (forklift/pallet.hpp): 0.98 N
  EXPECT_NEAR(rig.lift->status().lifted_n - empty, 0.98, 0.05);
}

// A driver killed while the forks carry a pallet (the servos hold their last goal) and started
// again: it holds the forks where they stand, it does not drop or re-home them.
TEST(Forklift, ARestartedDriverHoldsALoadedForkWhereItStands) {
  Rig rig;
  ASSERT_TRUE(rig.start());
  rig.lift->command({"carry", 0, 0});
  rig.run(2.0, 0.10);
  ASSERT_NEAR(rig.mech->height_mm(), rig.opt.carry_mm, 0.6);
  rig.lift.reset();  // killed: nothing talks to the servos for a while
  for (int k = 0; k < 3000; ++k) rig.mech->step(0.001, 0.10);
  EXPECT_NEAR(rig.mech->height_mm(), rig.opt.carry_mm, 1.0);
  ASSERT_TRUE(rig.start()) << rig.lift->status().error;
  EXPECT_NEAR(rig.lift->status().target_mm, rig.opt.carry_mm, 1.0);
  rig.run(2.0, 0.10);
  EXPECT_NEAR(rig.mech->height_mm(), rig.opt.carry_mm, 1.0);
  EXPECT_NEAR(rig.lift->status().height_mm, rig.opt.carry_mm, 1.0);
  EXPECT_FALSE(rig.lift->status().fault) << rig.lift->status().error;
}

TEST(Forklift, ASilentServoStopsEveryServoAndReports) {
  Rig rig;
  ASSERT_TRUE(rig.start());
  rig.lift->command({"carry", 0, 0});
  rig.run(0.3);
  rig.servos.find(2)->set_silent(true);
  rig.run(0.3);
  const auto& st = rig.lift->status();
  ASSERT_TRUE(st.fault);
  EXPECT_NE(st.error.find("servo 2: no reply"), std::string::npos) << st.error;
  EXPECT_FALSE(rig.servos.find(1)->torque_enabled()) << "the answering servo is stopped too";
  // A new command retries; while servo 2 is silent it faults again rather than hanging.
  rig.lift->command({"down", 0, 0});
  EXPECT_TRUE(rig.lift->status().fault);
  rig.servos.find(2)->set_silent(false);
  rig.lift->command({"carry", 0, 0});
  EXPECT_FALSE(rig.lift->status().fault) << rig.lift->status().error;
  rig.run(2.0);
  EXPECT_NEAR(rig.mech->height_mm(), rig.opt.carry_mm, 0.6)
      << "the command that restarted the bus is carried out";
}

TEST(Forklift, GarbageOnTheBusIsAFaultNotAHang) {
  Rig rig;
  rig.wire.set_garbage(true);
  EXPECT_FALSE(rig.start());
  EXPECT_TRUE(rig.lift->status().fault);
  EXPECT_NE(rig.lift->status().error.find("corrupt reply"), std::string::npos)
      << rig.lift->status().error;
  EXPECT_GT(rig.bus.bad_replies(), 0);
}

TEST(Forklift, OverloadIsReportedAndTheServosStop) {
  Rig rig;
  rig.opt.torque_limit = 0.1;
  ASSERT_TRUE(rig.start());
  rig.lift->command({"carry", 0, 0});
  rig.run(3.0, 1.5);  // far more than 10% torque can hold
  ASSERT_TRUE(rig.lift->status().fault);
  EXPECT_NE(rig.lift->status().error.find("overload"), std::string::npos)
      << rig.lift->status().error;
}

TEST(Forklift, RefusesBadCommands) {
  Rig rig;
  ASSERT_TRUE(rig.start());
  EXPECT_THROW(rig.lift->command({"sky", 0, 0}), std::invalid_argument);
  EXPECT_THROW(rig.lift->command({"", 1000.0, 0}), std::invalid_argument);
  EXPECT_THROW(rig.lift->command({"", NAN, 0}), std::invalid_argument);
  ForkliftOptions bad;
  bad.design = "scissor";
  EXPECT_THROW(Forklift(rig.bus, bad), std::invalid_argument);
}

TEST(Xl320, AnswersLikeTheControlTable) {
  xl320::ServoBus servos;
  servos.add(xl320::Servo(3, {}, 150.0));
  LoopbackTransport wire(servos);
  DynamixelBus bus(wire, {});
  Reply r = bus.ping(3);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(dxl::from_le(std::span(r.packet.params).subspan(0, 2)), 350u);
  r = bus.read(3, xl320::kPresentPosition, 2);
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(dxl::from_le(r.packet.params), 512u);  // 150 deg / 0.293
  // Read-only and out-of-table addresses are refused with the right error.
  const uint8_t v[2] = {1, 2};
  r = bus.write(3, xl320::kPresentPosition, v);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("access error"), std::string::npos) << r.error;
  r = bus.read(3, 50, 10);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("data range"), std::string::npos) << r.error;
  // EEPROM is locked while the torque is on.
  const uint8_t one = 1;
  ASSERT_TRUE(bus.write(3, xl320::kTorqueEnable, std::span(&one, 1)).ok);
  r = bus.write(3, xl320::kId, std::span(&one, 1));
  EXPECT_FALSE(r.ok);
  // Another id does not answer.
  r = bus.ping(9);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("no reply"), std::string::npos);
  EXPECT_EQ(xl320::baud_of(3), 1000000);
}

}  // namespace
}  // namespace mbot::forklift
