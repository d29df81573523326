// The simulator's lidar on a pseudo-terminal (lidar_link.hpp).
#include "sim/lidar_link.hpp"

#include <cmath>

#include "common/geometry.hpp"

namespace mbot::sim {

namespace {

lidar::rplidar::DeviceOptions sim_device() {
  lidar::rplidar::DeviceOptions o;
  o.info.firmware_minor = 16;  // standard scans only (see the header)
  return o;
}

}  // namespace

LidarLink::LidarLink(const std::string& link) : link_(link), dev_(sim_device()) { plug(); }

void LidarLink::plug() {
  if (pty_) return;
  pty_ = std::make_unique<forklift::PtyMaster>(link_);
  slave_ = pty_->slave_path();
  dev_ = lidar::rplidar::RplidarDevice(sim_device());
}

void LidarLink::unplug() { pty_.reset(); }

void LidarLink::update(const LaserScan* scan) {
  if (!pty_) return;
  uint8_t buf[512];
  for (int k = 0; k < 16; ++k) {
    const size_t n = pty_->read_some(buf);
    if (n == 0) break;
    const auto reply = dev_.receive(std::span(buf, n));
    if (!reply.empty()) pty_->write_all(reply);
  }
  if (!scan || !dev_.scanning()) return;
  std::vector<lidar::rplidar::Node> nodes;
  nodes.reserve(scan->ranges.size());
  for (size_t i = 0; i < scan->ranges.size(); ++i) {
    double deg = std::fmod(scan->thetas[i] * 180.0 / kPi, 360.0);
    if (deg < 0) deg += 360.0;
    nodes.push_back({deg, scan->ranges[i] * 1000.0, 47, false});
  }
  const auto bytes = dev_.revolution(nodes);
  if (!bytes.empty()) pty_->write_all(bytes);
}

}  // namespace mbot::sim
