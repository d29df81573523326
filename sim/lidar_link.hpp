// The simulator's lidar as a device: an RPLIDAR A1 (lidar/rplidar_device.hpp) on a
// pseudo-terminal (`sim --lidar-port LINK`), so that the lidar driver process reads the simulated
// scans through the real protocol, as it would read the robot's lidar. Serviced once a tick from
// the simulator's loop (before the tick is published), which keeps a lockstep run deterministic:
// what the driver sent before acknowledging a tick is answered before the next one.
//
// The emulated device reports firmware 1.16, so drivers use standard scans: the simulator's lidar
// turns the other way round from a real RPLIDAR (its beams come with decreasing angles), which
// the standard samples carry as they are but the express capsules' interpolation cannot.
#pragma once

#include <memory>
#include <string>

#include "common/laser_scan.hpp"
#include "forklift/serial_port.hpp"
#include "lidar/rplidar_device.hpp"

namespace mbot::sim {

class LidarLink {
 public:
  explicit LidarLink(const std::string& link);
  /// Answers what the driver sent; streams `scan` (a finished turn, when given) while scanning.
  void update(const LaserScan* scan);
  /// Lockstep: answers what the driver sent until it has read `host_written` bytes in all (the
  /// driver's count), waiting up to timeout_ms. False on the timeout.
  bool catch_up(int64_t host_written, int timeout_ms);
  /// Bytes written to the driver since plugged in.
  int64_t written() const { return written_; }
  const std::string& slave_path() const { return slave_; }
  const lidar::rplidar::RplidarDevice& device() const { return dev_; }
  /// The USB cable out: the pseudo-terminal goes away and the device powers off (a new one
  /// starts from reset when plugged back in).
  void unplug();
  void plug();
  bool plugged() const { return pty_ != nullptr; }

 private:
  std::string link_, slave_;
  void serve();
  void write(const std::vector<uint8_t>& bytes);
  std::unique_ptr<forklift::PtyMaster> pty_;
  lidar::rplidar::RplidarDevice dev_;
  int64_t written_ = 0, read_ = 0;
};

}  // namespace mbot::sim
