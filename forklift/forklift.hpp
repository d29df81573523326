// The forklift driver: fork height in millimetres over one or two XL-320 servos on a Dynamixel
// bus, for both of the BotLab report's designs:
//   rack_pinion - two servos, one per side, mirrored; they must move together, or the forks tilt
//                 (the report's failure). Both follow one height ramp; when their heights differ
//                 by more than sync_tolerance_mm the leader holds until the other catches up.
//   gantry      - one servo on a V-slot gantry (the report's smoother design).
// Height = (servo angle - zero angle) * direction * mm_per_deg, per servo (the calibration).
// A servo error, a lost bus or a servo that stops answering stops every servo (torque off) and
// puts the driver in a fault it reports, until the next command finds the servos answering.
//
// Pure library: the caller gives the time step and the transport.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/settings.hpp"
#include "forklift/bus.hpp"

namespace mbot::forklift {

struct ServoCalibration {
  int id = 1;
  int direction = 1;       ///< +1: height grows with the servo angle
  double zero_deg = 10.0;  ///< servo angle at fork height 0
};

struct ForkliftOptions {
  std::string design = "rack_pinion";  ///< rack_pinion | gantry
  ServoCalibration servo_a{1, 1, 10.0};
  ServoCalibration servo_b{2, -1, 290.0};  ///< rack_pinion only (mirrored)
  double mm_per_deg = 0.4887;              ///< pinion radius 28 mm
  double min_mm = 0.0, max_mm = 135.0;
  double down_mm = 0.0, carry_mm = 30.0, stack_mm = 128.0;  ///< the named heights
  double speed_mm_s = 40.0;
  double sync_tolerance_mm = 2.0;
  double arrive_tolerance_mm = 1.0;
  double sag_mm_per_n = 0.0;  ///< fork sag per newton on the forks (0 = not compensated)
  double torque_limit = 1.0;  ///< fraction of the servo's maximum torque
  int max_missed = 3;         ///< updates a servo may miss before the driver faults
  double update_hz = 50.0;
  std::string port = "/dev/ttyACM1";
  int baud = 1000000;
  BusOptions bus;
  bool sync_correction = true;  ///< off only to show what it corrects
};

settings::Fields forklift_fields(ForkliftOptions& o);

struct ForkliftCommand {
  std::string name;  ///< "down", "carry", "stack" or "" (use height_mm)
  double height_mm = 0.0;
  double speed_mm_s = 0.0;  ///< 0 = the default speed
};

struct ServoState {
  int id = 0;
  bool answering = false;
  double height_mm = 0.0;
  double load = 0.0;  ///< fraction of the maximum torque, signed as the height
  int temperature_c = 0;
  double voltage = 0.0;
  bool moving = false;
  uint8_t hardware_error = 0;
};

struct ForkliftStatus {
  double height_mm = 0.0;  ///< mean of the servos
  double target_mm = 0.0;
  double setpoint_mm = 0.0;
  bool moving = false;
  double load = 0.0;      ///< largest |load| fraction
  double lifted_n = 0.0;  ///< force on the forks estimated from the loads
  int temperature_c = 0;
  double sync_error_mm = 0.0;  ///< height a - height b
  bool out_of_sync = false;
  int sync_corrections = 0;
  bool fault = false;
  std::string error;
  std::vector<ServoState> servos;
};

class Forklift {
 public:
  Forklift(DynamixelBus& bus, const ForkliftOptions& o);
  /// Pings the servos, sets speed and torque limits and enables torque; false (and a fault)
  /// when one does not answer.
  bool start();
  /// Throws std::invalid_argument for an unknown name or a height outside [min_mm, max_mm].
  void command(const ForkliftCommand& c);
  /// One control cycle: read the servos, advance the ramp, keep them in sync, write the goals.
  const ForkliftStatus& update(double dt_s);
  /// Torque off on every servo (best effort; the bus may be gone).
  void stop();
  const ForkliftStatus& status() const { return st_; }
  const ForkliftOptions& options() const { return o_; }
  double height_of_name(const std::string& name) const;

 private:
  bool read_servo(size_t i);
  void fault(const std::string& why);
  void write_goals(const std::vector<double>& heights_mm);
  double servo_deg(size_t i, double height_mm) const;

  DynamixelBus& bus_;
  ForkliftOptions o_;
  std::vector<ServoCalibration> cal_;
  std::vector<int> missed_;
  ForkliftStatus st_;
  double speed_mm_s_;
  bool started_ = false;
};

}  // namespace mbot::forklift
