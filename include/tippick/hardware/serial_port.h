#pragma once
/// Byte links to the motor controllers: a POSIX serial port (termios), a link over any
/// file descriptor, and a pseudo-terminal for the simulated arm. Every failure of the
/// device is a DeviceError naming it.

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "tippick/hardware/device_error.h"

namespace tippick {

/// A bidirectional byte stream.
class ByteLink {
 public:
  virtual ~ByteLink() = default;
  /// Writes all of `bytes`; throws DeviceError.
  virtual void Write(const std::vector<std::uint8_t>& bytes) = 0;
  /// What arrives within `timeout` (as soon as anything does); empty on timeout.
  /// Throws DeviceError when the device closes or fails.
  virtual std::vector<std::uint8_t> Read(std::chrono::milliseconds timeout) = 0;
  /// The device's name for messages, e.g. its path.
  virtual std::string Name() const { return "byte link"; }
};

/// A ByteLink over a non-blocking file descriptor it does not own. A read of 0 bytes
/// after poll() said readable, EIO, or POLLHUP/POLLERR with nothing to read is the
/// device closed (DeviceError kIo). Timeouts run on the monotonic clock.
class FdLink : public ByteLink {
 public:
  /// `fd` must be open and O_NONBLOCK; a write that cannot progress for
  /// `write_timeout` is DeviceError kNotResponding.
  FdLink(int fd, std::string name,
         std::chrono::milliseconds write_timeout = std::chrono::milliseconds(1000));
  void Write(const std::vector<std::uint8_t>& bytes) override;
  std::vector<std::uint8_t> Read(std::chrono::milliseconds timeout) override;
  std::string Name() const override { return name_; }
  int fd() const { return fd_; }

 private:
  int fd_;
  std::string name_;
  std::chrono::milliseconds write_timeout_;
};

/// A serial port in raw 8N1 at a given baud rate, opened O_NOCTTY | O_NONBLOCK, its
/// buffers flushed on opening. Asks nothing a Linux pseudo-terminal refuses: exclusive
/// use (TIOCEXCL) is requested but not required, modem lines are ignored (CLOCAL).
class SerialPort : public ByteLink {
 public:
  /// Opens `path`; DeviceError kIo when it cannot be opened or is not a terminal,
  /// InputError (kInvalidData) for a baud rate termios does not name.
  static SerialPort Open(const std::string& path, int baud = 115200);

  SerialPort(SerialPort&& other) noexcept;
  SerialPort& operator=(SerialPort&& other) noexcept;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;
  ~SerialPort() override;

  void Write(const std::vector<std::uint8_t>& bytes) override { link_.Write(bytes); }
  std::vector<std::uint8_t> Read(std::chrono::milliseconds timeout) override {
    return link_.Read(timeout);
  }
  std::string Name() const override { return link_.Name(); }

 private:
  SerialPort(int fd, const std::string& path) : link_(fd, path) {}
  FdLink link_;
};

/// A pseudo-terminal pair from openpty(): the master (non-blocking) for the simulated
/// arm, the slave's path for the host to open as its serial port; the line is raw.
/// The slave stays open here too (slave_fd), so that the master reads no EIO while no
/// host has the port open. Closes what it holds on destruction (-1: nothing).
struct PseudoTerminal {
  int master_fd = -1;
  int slave_fd = -1;
  std::string slave_path;

  PseudoTerminal() = default;
  PseudoTerminal(PseudoTerminal&& other) noexcept;
  PseudoTerminal& operator=(PseudoTerminal&& other) noexcept;
  PseudoTerminal(const PseudoTerminal&) = delete;
  PseudoTerminal& operator=(const PseudoTerminal&) = delete;
  ~PseudoTerminal();
};

/// Opens a raw pseudo-terminal pair; DeviceError kIo when the system has none to give.
PseudoTerminal OpenPseudoTerminal();

}  // namespace tippick
