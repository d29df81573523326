// The calibration's PWM sweep on the simulated robot (see calibration_sweep.hpp).
#include "evals/calibration_sweep.hpp"

#include <random>

#include "evals/eval_common.hpp"
#include "evals/sim_robot.hpp"

namespace mbot::evals {

std::vector<fw::SweepPoint> pwm_sweep(const sim::SimConfig& base, uint64_t seed,
                                      const std::vector<double>& duties, double settle_s,
                                      double measure_s) {
  evals::SimRobotConfig rc;
  rc.sim = base;
  rc.seed = seed;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 0.03);
  for (auto& m : rc.sim.motor) {
    m.slope_pos *= 1 + n(rng), m.slope_neg *= 1 + n(rng);
    m.intercept_pos *= 1 + n(rng), m.intercept_neg *= 1 + n(rng);
  }
  evals::SimRobot robot(evals::open_room(20.0), rc);
  auto& s = robot.simulator();  // the raw PWM sweep bypasses the firmware
  std::vector<fw::SweepPoint> pts;
  for (double d : duties) {
    s.set_pwm(d, d);
    s.advance_to(s.now_us() + static_cast<int64_t>(settle_s * 1e6));
    const int64_t t0 = s.now_us(), l0 = s.ticks(0), r0 = s.ticks(1);
    s.advance_to(t0 + static_cast<int64_t>(measure_s * 1e6));
    const double dt = (s.now_us() - t0) * 1e-6;
    const double k = 2 * kPi / rc.sim.ticks_per_rev / dt;
    pts.push_back({d, {(s.ticks(0) - l0) * k, (s.ticks(1) - r0) * k}});
    s.set_pose(s.world().start);  // keep the robot in the room
  }
  return pts;
}

}  // namespace mbot::evals
