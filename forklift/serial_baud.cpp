// Any baud rate (serial_baud.hpp). A file of its own: <asm/termbits.h>, which has termios2,
// clashes with the <termios.h> of serial_port.cpp.
#include "forklift/serial_baud.hpp"

#include <asm/termbits.h>
#include <sys/ioctl.h>

namespace mbot::forklift {

bool set_any_baud(int fd, int baud) {
  if (baud <= 0) return false;
  termios2 t{};
  if (::ioctl(fd, TCGETS2, &t) != 0) return false;
  t.c_cflag &= ~static_cast<tcflag_t>(CBAUD | (CBAUD << IBSHIFT));
  t.c_cflag |= BOTHER | (BOTHER << IBSHIFT);
  t.c_ispeed = t.c_ospeed = static_cast<speed_t>(baud);
  if (::ioctl(fd, TCSETS2, &t) != 0) return false;
  return read_baud(fd) == baud;
}

int read_baud(int fd) {
  termios2 t{};
  if (::ioctl(fd, TCGETS2, &t) != 0) return -1;
  return static_cast<int>(t.c_ospeed);
}

}  // namespace mbot::forklift
