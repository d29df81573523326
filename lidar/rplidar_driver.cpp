// The host side of an RPLIDAR (rplidar_driver.hpp).
#include "lidar/rplidar_driver.hpp"

#include <fmt/format.h>

namespace mbot::lidar {

using rplidar::ResponseParser;

settings::Fields driver_fields(DriverOptions& o) {
  settings::Fields f;
  f.text("port", o.port, "--port", "the lidar's serial port")
      .num("baud", o.baud, "--baud", "bit/s (115200: A1, A2M8; 256000: A2M7, A2M12, A3)", 9600, 3000000)
      .flag("express", o.express, "--express", "express scans when the firmware has them")
      .num("motor_pwm", o.motor_pwm, "--motor-pwm", "an A2's motor PWM (accessory board)", 0, 1023)
      .num("reply_timeout_s", o.reply_timeout_s, "--reply-timeout",
           "s to wait for an answer before starting again", 0.05, 60)
      .num("data_timeout_s", o.data_timeout_s, "--data-timeout",
           "s without a sample while scanning before starting again", 0.05, 60)
      .num("scan.min_range_m", o.scan.min_range_m, "--min-range", "m: shorter returns dropped", 0,
           5)
      .num("scan.max_range_m", o.scan.max_range_m, "--max-range", "m: longer returns dropped", 0.5,
           100)
      .num("scan.min_samples", o.scan.min_samples, "", "samples a turn needs to be published", 1,
           100000)
      .num("scan.max_turn_s", o.scan.max_turn_s, "", "s: a longer turn (a stall) is dropped", 0.05,
           10);
  return f;
}

void RplidarDriver::restart(double now_s) {
  parser_.expect_descriptor();
  asm_.reset();
  state_ = State::kStopping;
  stop_sent_ = false;
  since_s_ = now_s;
}

void RplidarDriver::send(uint8_t cmd, Output& out, double now_s) {
  const auto r = rplidar::request(cmd);
  out.send.insert(out.send.end(), r.begin(), r.end());
  parser_.expect_descriptor();
  since_s_ = now_s;
}

void RplidarDriver::fail(const std::string& why, Output& out, double now_s) {
  ++restarts_;
  out.said.push_back(fmt::format("lidar: {}; starting again ({})", why, restarts_));
  restart(now_s);
}

RplidarDriver::Output RplidarDriver::step(double now_s, std::span<const uint8_t> received,
                                          int64_t utime) {
  Output out;
  out.motor_on = state_ == State::kStartScan || state_ == State::kScanning;
  for (const auto& e : parser_.feed(received)) on_event(e, out, now_s, utime);
  switch (state_) {
    case State::kStopping:  // STOP, then at least 1 ms before the next request
      if (!stop_sent_) {
        const auto r = rplidar::request(rplidar::kStop);
        out.send.insert(out.send.end(), r.begin(), r.end());
        stop_sent_ = true;
        since_s_ = now_s;
      } else if (now_s - since_s_ >= 2e-3) {
        send(rplidar::kGetHealth, out, now_s);
        state_ = State::kHealth;
      }
      break;
    case State::kHealth:
    case State::kInfo:
    case State::kStartScan:
      if (now_s - since_s_ > o_.reply_timeout_s) fail("no answer from the lidar", out, now_s);
      break;
    case State::kScanning:
      if (now_s - last_data_s_ > o_.data_timeout_s) fail("the lidar stopped sending", out, now_s);
      break;
  }
  return out;
}

void RplidarDriver::on_event(const ResponseParser::Event& e, Output& out, double now_s,
                             int64_t utime) {
  using K = ResponseParser::Event::Kind;
  if (e.kind == K::kHealth && state_ == State::kHealth) {
    if (e.health.status == 2) {  // protection stop: only a reset leaves it
      const auto r = rplidar::request(rplidar::kReset);
      out.send.insert(out.send.end(), r.begin(), r.end());
      fail(fmt::format("health error (code {:#x}): reset", e.health.error_code), out, now_s);
      return;
    }
    if (e.health.status == 1)
      out.said.push_back(fmt::format("lidar: health warning (code {:#x})", e.health.error_code));
    send(rplidar::kGetInfo, out, now_s);
    state_ = State::kInfo;
  } else if (e.kind == K::kInfo && state_ == State::kInfo) {
    info_ = e.info;
    const bool a2 = (info_.model >> 4) == 2;
    express_ = o_.express && (info_.firmware_major > 1 ||
                              (info_.firmware_major == 1 && info_.firmware_minor >= 17));
    out.said.push_back(
        fmt::format("lidar: model {:#x} (A{}), firmware {}.{:02d}, hardware {}, {} scans",
                    info_.model, info_.model >> 4, info_.firmware_major, info_.firmware_minor,
                    info_.hardware, express_ ? "express" : "standard"));
    if (a2) {
      const auto p = rplidar::motor_pwm_request(static_cast<uint16_t>(o_.motor_pwm));
      out.send.insert(out.send.end(), p.begin(), p.end());
    }
    out.motor_on = true;
    const auto r = express_ ? rplidar::express_scan_request() : rplidar::request(rplidar::kScan);
    out.send.insert(out.send.end(), r.begin(), r.end());
    parser_.expect_descriptor();
    since_s_ = now_s;
    state_ = State::kStartScan;
  } else if (e.kind == K::kDescriptor && state_ == State::kStartScan && e.descriptor.mode == 1) {
    state_ = State::kScanning;
    last_data_s_ = now_s;
  } else if (e.kind == K::kNode && state_ == State::kScanning) {
    last_data_s_ = now_s;
    if (auto s = asm_.add(e.node, utime)) out.scans.push_back(std::move(*s));
  }
}

}  // namespace mbot::lidar
