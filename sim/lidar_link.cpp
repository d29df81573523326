// The simulator's lidar on a pseudo-terminal (lidar_link.hpp).
#include "sim/lidar_link.hpp"

#include <poll.h>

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
  written_ = read_ = 0;
}

void LidarLink::unplug() { pty_.reset(); }

void LidarLink::write(const std::vector<uint8_t>& bytes) {
  if (bytes.empty()) return;
  pty_->write_all(bytes);
  written_ += static_cast<int64_t>(bytes.size());
}

void LidarLink::serve() {
  uint8_t buf[512];
  for (int k = 0; k < 16; ++k) {
    const size_t n = pty_->read_some(buf);
    if (n == 0) break;
    read_ += static_cast<int64_t>(n);
    write(dev_.receive(std::span(buf, n)));
  }
}

bool LidarLink::catch_up(int64_t host_written, int timeout_ms) {
  for (int i = 0; pty_ && read_ < host_written; ++i) {
    if (i > timeout_ms) return false;
    serve();
    if (read_ >= host_written) break;
    pollfd p{pty_->fd(), POLLIN, 0};
    ::poll(&p, 1, 1);
  }
  return true;
}

void LidarLink::update(const LaserScan* scan) {
  if (!pty_) return;
  serve();
  if (!scan || !dev_.scanning()) return;
  std::vector<lidar::rplidar::Node> nodes;
  nodes.reserve(scan->ranges.size());
  for (size_t i = 0; i < scan->ranges.size(); ++i) {
    double deg = std::fmod(scan->thetas[i] * 180.0 / kPi, 360.0);
    if (deg < 0) deg += 360.0;
    nodes.push_back({deg, scan->ranges[i] * 1000.0, 47, false});
  }
  write(dev_.revolution(nodes));
}

}  // namespace mbot::sim
