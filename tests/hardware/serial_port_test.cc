#include "tippick/hardware/serial_port.h"

#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "tippick/errors.h"

namespace tippick {
namespace {

using Bytes = std::vector<std::uint8_t>;
using std::chrono::milliseconds;

// Reads from `link` until `count` bytes came or a read times out.
Bytes ReadCount(ByteLink& link, std::size_t count) {
  Bytes got;
  while (got.size() < count) {
    const Bytes part = link.Read(milliseconds(2000));
    if (part.empty()) break;
    got.insert(got.end(), part.begin(), part.end());
  }
  return got;
}

Bytes Pattern(std::size_t size) {
  Bytes bytes(size);
  for (std::size_t i = 0; i < size; ++i) bytes[i] = static_cast<std::uint8_t>((i * 37 + 11) % 256);
  return bytes;
}

TEST_CASE("serial port: bytes cross a pseudo-terminal both ways unaltered", "[hardware]") {
  PseudoTerminal pty = OpenPseudoTerminal();
  REQUIRE(pty.master_fd >= 0);
  REQUIRE(pty.slave_path.rfind("/dev/", 0) == 0);
  SerialPort port = SerialPort::Open(pty.slave_path);
  FdLink arm(pty.master_fd, "armsim");
  CHECK(port.Name() == pty.slave_path);
  // Every byte value, including the ones a cooked terminal would act on (CR, ^C, ^S,
  // ^D, DEL): raw mode passes them through.
  Bytes all(256);
  for (int i = 0; i < 256; ++i) all[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(i);
  port.Write(all);
  CHECK(ReadCount(arm, all.size()) == all);
  arm.Write(all);
  CHECK(ReadCount(port, all.size()) == all);
  // More than one read's worth, and more than the pty's buffer holds at once.
  const Bytes big = Pattern(3000);
  arm.Write(big);
  CHECK(ReadCount(port, big.size()) == big);
}

TEST_CASE("serial port: a read with nothing to read returns empty at its timeout", "[hardware]") {
  PseudoTerminal pty = OpenPseudoTerminal();
  SerialPort port = SerialPort::Open(pty.slave_path, 921600);
  FdLink arm(pty.master_fd, "armsim");
  CHECK(port.Read(milliseconds(20)).empty());
  CHECK(arm.Read(milliseconds(0)).empty());
  arm.Write({0x55});
  CHECK(port.Read(milliseconds(2000)) == Bytes{0x55});
}

TEST_CASE("serial port: closing the master is an I/O error for the reader on the slave",
          "[hardware]") {
  PseudoTerminal pty = OpenPseudoTerminal();
  SerialPort port = SerialPort::Open(pty.slave_path);
  ::close(pty.master_fd);
  pty.master_fd = -1;
  try {
    // Much longer than a hang-up takes to show; the read must end with an error, not
    // come back empty at its timeout.
    (void)port.Read(milliseconds(5000));
    FAIL("the read returned instead of reporting the closed device");
  } catch (const DeviceError& e) {
    CHECK(e.kind() == DeviceErrorKind::kIo);
    CHECK(e.device() == pty.slave_path);
    CHECK(std::string(e.what()).rfind(pty.slave_path + ": ", 0) == 0);
  }
}

TEST_CASE("serial port: a missing device or a non-terminal or an unknown baud rate is refused",
          "[hardware]") {
  try {
    (void)SerialPort::Open("/nonexistent/ttyUSB9");
    FAIL("opened a missing device");
  } catch (const DeviceError& e) {
    CHECK(e.kind() == DeviceErrorKind::kIo);
    CHECK(e.device() == "/nonexistent/ttyUSB9");
  }
  try {
    (void)SerialPort::Open("/dev/null");
    FAIL("opened /dev/null as a serial port");
  } catch (const DeviceError& e) {
    CHECK(e.kind() == DeviceErrorKind::kIo);
  }
  PseudoTerminal pty = OpenPseudoTerminal();
  CHECK_THROWS_AS(SerialPort::Open(pty.slave_path, 12345), InputError);
}

}  // namespace
}  // namespace tippick
