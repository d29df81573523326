#include "forklift/serial_port.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "forklift/serial_baud.hpp"

namespace mbot::forklift {
namespace {

speed_t speed_of(int baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 921600:
      return B921600;
    case 1000000:
      return B1000000;
    case 2000000:
      return B2000000;
    case 3000000:
      return B3000000;
    default:
      return 0;
  }
}

void make_raw(int fd, speed_t speed, const std::string& what) {
  termios tio{};
  if (tcgetattr(fd, &tio) != 0)
    throw std::runtime_error(
        fmt::format("{}: not a serial device ({})", what, std::strerror(errno)));
  cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | CRTSCTS);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  if (speed) {
    cfsetispeed(&tio, speed);
    cfsetospeed(&tio, speed);
  }
  if (tcsetattr(fd, TCSANOW, &tio) != 0)
    throw std::runtime_error(fmt::format("{}: cannot configure ({})", what, std::strerror(errno)));
}

}  // namespace

SerialPort::SerialPort(const std::string& path, int baud) : path_(path) {
  // a rate with a B constant through termios; any other (256000: RPLIDAR A2M7, A2M12, A3)
  // through termios2 once the port is raw
  constexpr int kMinBaud = 300, kMaxBaud = 4000000;
  if (baud < kMinBaud || baud > kMaxBaud)
    throw std::runtime_error(fmt::format("{}: unsupported baud rate {} ({} to {} bit/s)", path,
                                         baud, kMinBaud, kMaxBaud));
  const speed_t sp = speed_of(baud);
  fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0)
    throw std::runtime_error(
        fmt::format("{}: cannot open the serial port ({})", path, std::strerror(errno)));
  try {
    make_raw(fd_, sp, path);
    errno = 0;
    if (!sp && !set_any_baud(fd_, baud)) {
      const char* why = errno ? std::strerror(errno) : "another rate read back";
      throw std::runtime_error(
          fmt::format("{}: the device refuses {} bit/s ({})", path, baud, why));
    }
  } catch (...) {
    ::close(fd_);
    throw;
  }
}

SerialPort::~SerialPort() {
  if (fd_ >= 0) ::close(fd_);
}

void SerialPort::write(std::span<const uint8_t> bytes) {
  size_t off = 0;
  while (off < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + off, bytes.size() - off);
    if (n > 0) {
      off += static_cast<size_t>(n);
    } else if (n < 0 && (errno == EAGAIN || errno == EINTR)) {
      pollfd p{fd_, POLLOUT, 0};
      if (::poll(&p, 1, 100) <= 0) throw std::runtime_error(path_ + ": write timed out");
    } else {
      throw std::runtime_error(fmt::format("{}: write failed ({})", path_, std::strerror(errno)));
    }
  }
}

size_t SerialPort::read(std::span<uint8_t> buf, int timeout_ms) {
  pollfd p{fd_, POLLIN, 0};
  const int r = ::poll(&p, 1, timeout_ms);
  if (r <= 0) return 0;
  if (p.revents & (POLLERR | POLLHUP | POLLNVAL)) {
    if (!(p.revents & POLLIN)) throw std::runtime_error(path_ + ": device gone (hang-up)");
  }
  const ssize_t n = ::read(fd_, buf.data(), buf.size());
  if (n < 0) {
    if (errno == EAGAIN || errno == EINTR) return 0;
    throw std::runtime_error(fmt::format("{}: read failed ({})", path_, std::strerror(errno)));
  }
  return static_cast<size_t>(n);
}

void SerialPort::drain_input() { tcflush(fd_, TCIFLUSH); }

PtyMaster::PtyMaster(const std::string& link) : link_(link) {
  fd_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (fd_ < 0 || grantpt(fd_) != 0 || unlockpt(fd_) != 0) {
    throw std::runtime_error(
        fmt::format("cannot create a pseudo-terminal ({})", std::strerror(errno)));
  }
  const char* name = ptsname(fd_);
  if (!name) throw std::runtime_error("pseudo-terminal without a name");
  slave_ = name;
  ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) | O_NONBLOCK);
  termios tio{};
  if (tcgetattr(fd_, &tio) == 0) {
    cfmakeraw(&tio);
    tcsetattr(fd_, TCSANOW, &tio);
  }
  if (!link_.empty()) {
    ::unlink(link_.c_str());
    if (::symlink(slave_.c_str(), link_.c_str()) != 0) {
      throw std::runtime_error(
          fmt::format("{}: cannot link to {} ({})", link_, slave_, std::strerror(errno)));
    }
  }
}

PtyMaster::~PtyMaster() {
  if (!link_.empty()) ::unlink(link_.c_str());
  if (fd_ >= 0) ::close(fd_);
}

size_t PtyMaster::read_some(std::span<uint8_t> buf) {
  const ssize_t n = ::read(fd_, buf.data(), buf.size());
  return n > 0 ? static_cast<size_t>(n) : 0;  // EAGAIN, or EIO while no slave is open
}

void PtyMaster::write_all(std::span<const uint8_t> bytes) {
  size_t off = 0;
  int spins = 0;
  while (off < bytes.size() && spins < 100) {
    const ssize_t n = ::write(fd_, bytes.data() + off, bytes.size() - off);
    if (n > 0) {
      off += static_cast<size_t>(n);
    } else {
      ++spins;
      pollfd p{fd_, POLLOUT, 0};
      ::poll(&p, 1, 1);
    }
  }
}

}  // namespace mbot::forklift
