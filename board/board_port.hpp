// The board's serial port as the board_link process keeps it: opened (again) every reopen_s
// while it is missing, and dropped on the first error (the board unplugged), never fatal.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "forklift/serial_port.hpp"

namespace mbot::board {

class BoardPort {
 public:
  BoardPort(std::string path, double reopen_s) : path_(std::move(path)), reopen_s_(reopen_s) {}
  /// Opens the port when it is missing and due (t: seconds, any clock); true when it just opened.
  /// `said` gets what a user should read (the open, and each new reason it failed).
  bool ensure(double t, std::vector<std::string>& said);
  bool open() const { return port_ != nullptr; }
  int fd() const { return port_ ? port_->fd() : -1; }
  /// What has arrived, waiting up to wait_ms for the first byte.
  std::vector<uint8_t> read(int wait_ms, std::vector<std::string>& said);
  void write(const std::vector<uint8_t>& bytes, std::vector<std::string>& said);
  const std::string& path() const { return path_; }
  int opens() const { return opens_; }

 private:
  void drop(const std::exception& e, std::vector<std::string>& said);
  std::string path_;
  double reopen_s_;
  std::unique_ptr<forklift::SerialPort> port_;
  double next_open_ = -1e300;
  std::string last_error_;
  int opens_ = 0;
};

}  // namespace mbot::board
