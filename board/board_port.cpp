// The board's serial port (board_port.hpp).
#include "board/board_port.hpp"

namespace mbot::board {

bool BoardPort::ensure(double t, std::vector<std::string>& said) {
  if (port_ || t < next_open_) return false;
  next_open_ = t + reopen_s_;
  try {
    port_ = std::make_unique<forklift::SerialPort>(path_, 115200);  // USB CDC: any rate
    ++opens_;
    last_error_.clear();
    said.push_back(path_ + " open");
    return true;
  } catch (const std::exception& e) {
    if (e.what() != last_error_) said.push_back(std::string(e.what()) + " (trying again)");
    last_error_ = e.what();
    return false;
  }
}

void BoardPort::drop(const std::exception& e, std::vector<std::string>& said) {
  said.push_back(path_ + ": " + e.what() + " (unplugged? trying again)");
  last_error_ = e.what();
  port_.reset();
}

std::vector<uint8_t> BoardPort::read(int wait_ms, std::vector<std::string>& said) {
  std::vector<uint8_t> got;
  try {
    uint8_t buf[4096];
    for (size_t n; port_ && (n = port_->read(buf, got.empty() ? wait_ms : 0)) > 0;)
      got.insert(got.end(), buf, buf + n);
  } catch (const std::exception& e) {
    drop(e, said);
  }
  return got;
}

void BoardPort::write(const std::vector<uint8_t>& bytes, std::vector<std::string>& said) {
  if (!port_ || bytes.empty()) return;
  try {
    port_->write(bytes);
  } catch (const std::exception& e) {
    drop(e, said);
  }
}

}  // namespace mbot::board
