#include "forklift/serial_port.hpp"

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "forklift/serial_baud.hpp"

namespace mbot::forklift {
namespace {

TEST(SerialPort, OpensAtARateWithATermiosConstant) {
  PtyMaster pty;
  SerialPort port(pty.slave_path(), 115200);
  EXPECT_EQ(read_baud(port.fd()), 115200);
}

// The RPLIDAR A2M7, A2M12 and A3 talk at 256000 bit/s, which has no B constant: termios2.
TEST(SerialPort, OpensAtARateWithoutATermiosConstant) {
  PtyMaster pty;
  SerialPort port(pty.slave_path(), 256000);
  EXPECT_EQ(read_baud(port.fd()), 256000);
  // and the bytes still pass both ways
  const std::array<uint8_t, 3> out{0xA5, 0x20, 0x00};
  port.write(out);
  std::vector<uint8_t> got(8);
  size_t n = 0;
  for (int i = 0; i < 100 && n == 0; ++i) {
    n = pty.read_some(got);
    if (n == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_EQ(n, out.size());
  EXPECT_EQ(got[0], 0xA5);
  EXPECT_EQ(got[1], 0x20);
  pty.write_all(out);
  std::array<uint8_t, 8> in{};
  EXPECT_EQ(port.read(in, 500), out.size());
  EXPECT_EQ(in[0], 0xA5);
}

TEST(SerialPort, RefusesARateOutOfRangeAndAMissingDeviceByName) {
  PtyMaster pty;
  try {
    SerialPort port(pty.slave_path(), 12);
    FAIL() << "12 bit/s accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("unsupported baud rate 12"), std::string::npos)
        << e.what();
  }
  try {
    SerialPort port("/nonexistent/ttyUSB9", 256000);
    FAIL() << "a missing device opened";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/ttyUSB9: cannot open"), std::string::npos)
        << e.what();
  }
}

TEST(SerialPort, AnyBaudOnSomethingThatIsNotATerminalFails) {
  EXPECT_FALSE(set_any_baud(-1, 256000));
  EXPECT_EQ(read_baud(-1), -1);
}

}  // namespace
}  // namespace mbot::forklift
