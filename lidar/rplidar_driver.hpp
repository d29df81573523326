// The host side of one RPLIDAR A1/A2: the start sequence the Slamtec SDK uses (stop, health,
// info, the motor, then a standard or express scan as the firmware offers), the stream into
// LaserScans (scan_assembler.hpp), and a restart whenever the device stops answering or reports
// an error (protection stop: reset first). Pure: the caller gives the time and the bytes that
// arrived, and sends what comes back; the port itself is the process's.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "common/settings.hpp"
#include "lidar/rplidar.hpp"
#include "lidar/scan_assembler.hpp"

namespace mbot::lidar {

struct DriverOptions {
  std::string port = "/dev/ttyUSB0";  ///< an MBot's udev rules also name it /dev/rplidar
  int baud = 115200;                  ///< the A1 and A2M8 (256000: A2M7, A2M12, A3)
  bool express = true;                ///< express scans when the firmware has them (1.17 and later)
  int motor_pwm = 660;                ///< an A2's motor (the accessory board); an A1's is on DTR
  double reply_timeout_s = 1.0;       ///< for a descriptor or a single response
  double data_timeout_s = 1.0;        ///< no sample for this long while scanning: restart
  AssemblerOptions scan;
};
settings::Fields driver_fields(DriverOptions& o);

class RplidarDriver {
 public:
  enum class State { kStopping, kHealth, kInfo, kStartScan, kScanning };
  struct Output {
    std::vector<uint8_t> send;      ///< to the device, now
    std::vector<LaserScan> scans;   ///< finished turns
    std::vector<std::string> said;  ///< what a user should read (info, health, restarts)
    bool motor_on = false;          ///< the DTR line of an A1 (the process sets it)
  };
  explicit RplidarDriver(const DriverOptions& o = {}) : o_(o), asm_(o.scan) {}
  /// The port was (re)opened: start from the beginning.
  void restart(double now_s);
  /// Bytes that arrived by now_s (utime: the clock scans are stamped in).
  Output step(double now_s, std::span<const uint8_t> received, int64_t utime);

  State state() const { return state_; }
  const rplidar::Info& info() const { return info_; }
  bool express() const { return express_; }
  int restarts() const { return restarts_; }
  const ScanAssembler& assembler() const { return asm_; }

 private:
  void send(uint8_t cmd, Output& out, double now_s);
  void on_event(const rplidar::ResponseParser::Event& e, Output& out, double now_s, int64_t utime);
  void fail(const std::string& why, Output& out, double now_s);

  DriverOptions o_;
  ScanAssembler asm_;
  rplidar::ResponseParser parser_;
  State state_ = State::kStopping;
  rplidar::Info info_;
  bool express_ = false, stop_sent_ = false;
  double since_s_ = 0, last_data_s_ = 0;
  int restarts_ = 0;
};

}  // namespace mbot::lidar
