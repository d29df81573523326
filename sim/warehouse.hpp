// The forklift's world in the simulator: the emulated fork servos (an XL-320 bus the forklift
// driver talks to over a pseudo-terminal) and the pallets as objects. Pallets are pushed when
// the robot's body or forks run into them (pushes counted), lifted when both forks are in their
// slots and rise under the slot ceiling, carried rigidly, put down where the forks lower, stacked
// when put down on a pallet they overlap enough, and dropped (counted) otherwise or when the
// forks tilt too far. The forks sag under the load (ForkGeometry::sag_mm_per_n).
//
// Not modelled (yet): pallets against walls. The lidar does not see pallets (it is mounted above
// them) unless SimConfig::lidar_sees_pallets (the sim process then hands them to the lidar).
#pragma once

#include <memory>
#include <vector>

#include "forklift/fork_mechanics.hpp"
#include "forklift/xl320.hpp"
#include "sim/world.hpp"

namespace mbot::sim {

struct WarehouseOptions {
  forklift::ForkGeometry mech;
  forklift::xl320::ServoModel servo;
  double fork_base_x = 0.09;  ///< m ahead of the axle where the forks leave the body
  double fork_length = 0.12;
  double fork_width = 0.02;
  double fork_thickness = 0.006;
  double fork_spacing = 0.08;   ///< centre to centre (the pallets' slot spacing)
  double min_insertion = 0.05;  ///< m of fork inside a pallet to lift it
  double stack_overlap = 0.7;   ///< footprint fraction over the pallet below to stand
  double max_tilt_deg = 8.0;    ///< fork tilt that drops a carried pallet
  double body_height = 0.20;    ///< the body pushes pallets lower than this
};

enum class PalletPlace { kFloor, kCarried, kStacked, kDropped };

struct PalletState {
  Pallet spec;
  double z = 0.0;  ///< bottom above the floor
  PalletPlace place = PalletPlace::kFloor;
  int on = -1;     ///< index of the pallet it stands on (stacked)
  Pose2 in_robot;  ///< carried: pose in the robot frame
};

class Warehouse {
 public:
  Warehouse(const World& world, const WarehouseOptions& o);
  /// Moves the servos and the forks by dt, then the pallets for the robot at `robot`.
  void step(double dt, const Pose2& robot, double body_radius);
  forklift::xl320::ServoBus& servo_bus() { return bus_; }
  const forklift::ForkMechanics& mechanics() const { return *mech_; }
  const std::vector<PalletState>& pallets() const { return pallets_; }
  std::vector<PalletState>& pallets() { return pallets_; }
  double payload_kg() const;
  /// Fork tip (bottom) height above the floor, m, under the current payload.
  double fork_height() const;
  int pushes() const { return pushes_; }
  /// The pallet (index) of the latest push, and whether the robot's body (else its forks) did it.
  int last_pushed() const { return last_pushed_; }
  bool last_push_by_body() const { return last_push_body_; }
  int drops() const { return drops_; }
  int lifts() const { return lifts_; }
  const WarehouseOptions& options() const { return o_; }

 private:
  void move_pallet(size_t i, double dx, double dy);
  void step_carried(size_t i, const Pose2& robot);
  void step_free(size_t i, const Pose2& robot, double body_radius);
  double support_under(size_t i, int* below) const;

  WarehouseOptions o_;
  forklift::xl320::ServoBus bus_;
  std::unique_ptr<forklift::ForkMechanics> mech_;
  std::vector<PalletState> pallets_;
  std::vector<double> push_episode_;  ///< displacement in the current contact, per pallet
  int pushes_ = 0, drops_ = 0, lifts_ = 0;
  int last_pushed_ = -1;
  bool last_push_body_ = false;
};

/// Footprint overlap of two pallets as a fraction of a's area (sampled on a 10x10 grid).
double footprint_overlap(const PalletState& a, const PalletState& b);

}  // namespace mbot::sim
