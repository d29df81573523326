// Baud rates without a termios B constant (Linux termios2, BOTHER): the RPLIDAR A2M7, A2M12 and
// A3 talk at 256000 bit/s, which POSIX termios cannot ask for.
#pragma once

namespace mbot::forklift {

/// Sets `fd`'s input and output speed to `baud` bit/s; false when the device refuses it or
/// reads back another rate (errno says why when the call failed).
bool set_any_baud(int fd, int baud);

/// The output speed `fd` is set to, in bit/s (-1 when it cannot be read).
int read_baud(int fd);

}  // namespace mbot::forklift
