// POSIX serial devices for the servo bus: a termios port (raw, 8N1, the servo's baud rate) and
// a pseudo-terminal pair, whose master side is the simulator's emulated servo bus and whose
// slave side the forklift driver opens like a USB-serial adapter.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "forklift/bus.hpp"

namespace mbot::forklift {

class SerialPort : public Transport {
 public:
  /// Opens and configures `path`; throws std::runtime_error naming the device and the reason
  /// ("no such device", an unsupported baud rate, not a terminal).
  SerialPort(const std::string& path, int baud);
  ~SerialPort() override;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;
  void write(std::span<const uint8_t> bytes) override;
  size_t read(std::span<uint8_t> buf, int timeout_ms) override;
  void drain_input() override;
  const std::string& path() const { return path_; }
  /// For poll(2) alongside other descriptors.
  int fd() const { return fd_; }

 private:
  int fd_ = -1;
  std::string path_;
};

/// The master side of a new pseudo-terminal (non-blocking, raw). When `link` is not empty a
/// symbolic link of that name points at the slave device (replacing an old link).
class PtyMaster {
 public:
  explicit PtyMaster(const std::string& link = "");
  ~PtyMaster();
  PtyMaster(const PtyMaster&) = delete;
  PtyMaster& operator=(const PtyMaster&) = delete;
  const std::string& slave_path() const { return slave_; }
  /// Whatever has arrived (never blocks).
  size_t read_some(std::span<uint8_t> buf);
  void write_all(std::span<const uint8_t> bytes);
  int fd() const { return fd_; }

 private:
  int fd_ = -1;
  std::string slave_, link_;
};

}  // namespace mbot::forklift
