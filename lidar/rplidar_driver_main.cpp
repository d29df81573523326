// rplidar_driver: an RPLIDAR A1/A2 on a serial port (lidar/rplidar_driver.hpp) publishing LIDAR,
// one lidar_t per turn with a time per beam, the way the simulator publishes it.
//   device     [lidar] port (default /dev/ttyUSB0; the simulator's --lidar-port
//              pseudo-terminal) and baud (115200: A1, A2M8; 256000: A2M7, A2M12, A3);
//              reopened every second while it is missing
//   subscribes MBOT_TIMESYNC: scans are stamped in the board's clock once it is heard (before:
//              the host's steady clock)
//   publishes  LIDAR
//   lockstep   with --lockstep NAME the simulator's SIM_DEVICE_BYTES ticks are the clock: at each
//              the bytes the simulator says it wrote are read, the driver steps, says on
//              SIM_DEVICE_BYTES what it wrote (the simulator reads that much before the next
//              tick), and acknowledges
//   settings   [lidar] of --config profiles, flags override
// The A1's motor is switched by the adapter's DTR line; this driver leaves DTR as the port opens
// it (asserted by Linux: the motor of an A1 on Slamtec's adapter then runs).
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <mbot_lcm_msgs/lidar_t.hpp>
#include <mbot_lcm_msgs/sim_device_bytes_t.hpp>
#include <memory>

#include "common/host_clock_lcm.hpp"
#include "common/messages_lcm.hpp"
#include "common/process_lcm.hpp"
#include "forklift/serial_port.hpp"
#include "lidar/rplidar_driver.hpp"

namespace {

// The port and the driver: opened (again) once a second while missing, read, stepped, written.
struct LidarPort {
  LidarPort(std::string p, int b, mbot::lidar::RplidarDriver& d)
      : path(std::move(p)), baud(b), drv(d) {}
  std::string path;
  int baud;
  mbot::lidar::RplidarDriver& drv;
  std::unique_ptr<mbot::forklift::SerialPort> port;
  double next_open = 0;
  std::string last_error;
  int published = 0;
  int64_t read_total = 0, written_total = 0;  ///< since the port opened (lockstep's counts)

  void open(double t) {
    next_open = t + 1.0;
    try {
      port = std::make_unique<mbot::forklift::SerialPort>(path, baud);
      read_total = written_total = 0;
      spdlog::info("rplidar_driver: {} open at {} bit/s", path, baud);
      drv.restart(t);
      last_error.clear();
    } catch (const std::exception& e) {
      if (e.what() != last_error) spdlog::error("rplidar_driver: {}", e.what());
      last_error = e.what();
    }
  }
  /// One driver step at time t on what the port has (in lockstep: until `need` bytes have
  /// been read since the port opened, up to half a second); the finished scans.
  std::vector<mbot::LaserScan> service(double t, int64_t utime, int wait_ms, int64_t need = 0) {
    if (!port && t >= next_open) open(t);
    std::vector<uint8_t> got;
    try {
      uint8_t buf[4096];
      for (int waits = 0; port && waits < 500;) {
        const size_t n = port->read(buf, read_total < need ? 1 : (got.empty() ? wait_ms : 0));
        read_total += static_cast<int64_t>(n);
        got.insert(got.end(), buf, buf + n);
        if (n == 0 && read_total >= need) break;
        if (n == 0) ++waits;
      }
      auto out = drv.step(t, got, utime);
      if (port && !out.send.empty()) port->write(out.send);
      if (port) written_total += static_cast<int64_t>(out.send.size());
      for (const auto& s : out.said) spdlog::info("rplidar_driver: {}", s);
      published += static_cast<int>(out.scans.size());
      return std::move(out.scans);
    } catch (const std::exception& e) {  // unplugged: reopened in a second
      spdlog::error("rplidar_driver: {}: {}", path, e.what());
      port.reset();
      return {};
    }
  }
};

}  // namespace

int main(int argc, char** argv) {
  using namespace mbot;
  using namespace mbot::lidar;
  DriverOptions o;
  auto options = [&](CLI::App&, settings::Settings& s) { s.bind("lidar", driver_fields(o)); };
  return run_process(
      argc, argv, {"rplidar_driver", "RPLIDAR A1/A2 driver"}, options, [&](const ProcessFlags& pf) {
        const ChannelNames name(pf.channel_overrides,
                                {"LIDAR", "MBOT_TIMESYNC", "SIM_ACK", "SIM_DEVICE_BYTES"});
        Bus bus(pf.url);
        const auto& stop_requested = install_stop_signals();
        using Clock = std::chrono::steady_clock;
        const auto t0 = Clock::now();
        auto now_s = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
        const HostClock host(bus, name("MBOT_TIMESYNC"), false);
        auto utime_now = [&] {
          return host.now_us().value_or(static_cast<int64_t>(now_s() * 1e6));
        };
        RplidarDriver drv(o);
        LidarPort lp(o.port, o.baud, drv);
        int published = 0;
        auto service = [&](double t, int64_t utime, int wait_ms, int64_t need = 0) {
          for (const auto& sc : lp.service(t, utime, wait_ms, need))
            bus.publish(name("LIDAR"), to_lcm(sc));
          published = lp.published;
        };
        if (!pf.lockstep.empty()) {
          int64_t last_tick = -1;
          bus.subscribe<mbot_lcm_msgs::sim_device_bytes_t>(
              name("SIM_DEVICE_BYTES"), [&](const auto& m) {
                if (m.device != "lidar") return;
                if (m.utime > last_tick) service(m.utime * 1e-6, m.utime, 0, m.written);
                last_tick = std::max(last_tick, m.utime);
                mbot_lcm_msgs::sim_device_bytes_t mine{m.utime, "lidar_host", lp.written_total};
                bus.publish(name("SIM_DEVICE_BYTES"), mine);
                publish_ack(bus, name("SIM_ACK"), m.utime, pf.lockstep);
              });
          while (!stop_requested) bus.handle(100);
        } else {
          while (!stop_requested) {
            while (bus.raw().handleTimeout(0) > 0) {  // what arrived, without blocking
            }
            service(now_s(), utime_now(), 10);
          }
        }
        spdlog::info("rplidar_driver: stopped; {} scans published, {} restarts, {} turns dropped",
                     published, drv.restarts(), drv.assembler().dropped_turns());
        return 0;
      });
}
