#include "tippick/hardware/serial_port.h"

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <utility>

#include "tippick/errors.h"

namespace tippick {
namespace {

using Millis = std::chrono::milliseconds;
using Steady = std::chrono::steady_clock;

// What one read() takes at most; a 64-byte packet at 115200 baud lasts 5.6 ms.
constexpr std::size_t kReadChunk = 4096;

[[noreturn]] void ThrowErrno(DeviceErrorKind kind, const std::string& device,
                             const std::string& what) {
  throw DeviceError(kind, device, what + ": " + std::strerror(errno));
}

// Milliseconds left to `deadline` for poll(), rounded up so that poll() does not return
// just before it; 0 once passed.
int MillisLeft(Steady::time_point deadline) {
  const auto left = std::chrono::ceil<Millis>(deadline - Steady::now()).count();
  return left > 0 ? static_cast<int>(std::min<long long>(left, 1 << 30)) : 0;
}

// poll() for `events` until `deadline`: the revents, 0 on timeout; EINTR resumes.
short PollUntil(int fd, short events, Steady::time_point deadline, const std::string& device) {
  for (;;) {
    pollfd entry{fd, events, 0};
    const int ready = ::poll(&entry, 1, MillisLeft(deadline));
    if (ready > 0) return entry.revents;
    if (ready == 0) {
      if (Steady::now() >= deadline) return 0;
      continue;
    }
    if (errno != EINTR) ThrowErrno(DeviceErrorKind::kIo, device, "poll failed");
  }
}

speed_t BaudConstant(int baud, const std::string& path) {
  static constexpr std::array<std::pair<int, speed_t>, 12> kRates{{{9600, B9600},
                                                                   {19200, B19200},
                                                                   {38400, B38400},
                                                                   {57600, B57600},
                                                                   {115200, B115200},
                                                                   {230400, B230400},
                                                                   {460800, B460800},
                                                                   {500000, B500000},
                                                                   {921600, B921600},
                                                                   {1000000, B1000000},
                                                                   {2000000, B2000000},
                                                                   {3000000, B3000000}}};
  for (const auto& [rate, constant] : kRates) {
    if (rate == baud) return constant;
  }
  ThrowInvalidData(path + ": baud: " + std::to_string(baud) +
                   " is not a rate termios names (9600 to 3000000, e.g. 115200)");
}

// Raw 8N1, no flow control, modem lines ignored; read() returns as soon as one byte is
// there (VMIN 1), so that with O_NONBLOCK "nothing yet" is EAGAIN and 0 is end of file.
termios RawTermios(termios t) {
  cfmakeraw(&t);
  t.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | CSTOPB | CRTSCTS);
  t.c_cflag |= CS8 | CLOCAL | CREAD;
  t.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  t.c_cc[VMIN] = 1;
  t.c_cc[VTIME] = 0;
  return t;
}

}  // namespace

FdLink::FdLink(int fd, std::string name, Millis write_timeout)
    : fd_(fd), name_(std::move(name)), write_timeout_(write_timeout) {}

void FdLink::Write(const std::vector<std::uint8_t>& bytes) {
  const Steady::time_point deadline = Steady::now() + write_timeout_;
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK)
      ThrowErrno(DeviceErrorKind::kIo, name_, "write failed");
    const short revents = PollUntil(fd_, POLLOUT, deadline, name_);
    if (revents == 0) {
      throw DeviceError(DeviceErrorKind::kNotResponding, name_,
                        "write blocked for " + std::to_string(write_timeout_.count()) + " ms");
    }
    if ((revents & (POLLHUP | POLLERR | POLLNVAL)) && !(revents & POLLOUT)) {
      throw DeviceError(DeviceErrorKind::kIo, name_, "device closed while writing");
    }
  }
}

std::vector<std::uint8_t> FdLink::Read(Millis timeout) {
  const Steady::time_point deadline = Steady::now() + timeout;
  for (;;) {
    const short revents = PollUntil(fd_, POLLIN, deadline, name_);
    if (revents == 0) return {};
    if (revents & POLLNVAL)
      throw DeviceError(DeviceErrorKind::kIo, name_, "not an open file descriptor");
    if (revents & POLLIN) {
      std::vector<std::uint8_t> bytes(kReadChunk);
      const ssize_t n = ::read(fd_, bytes.data(), bytes.size());
      if (n > 0) {
        bytes.resize(static_cast<std::size_t>(n));
        return bytes;
      }
      if (n == 0) throw DeviceError(DeviceErrorKind::kIo, name_, "device closed (end of file)");
      if (errno == EINTR || errno == EAGAIN || errno == EWOULDBLOCK) continue;
      ThrowErrno(DeviceErrorKind::kIo, name_, "read failed");
    }
    // POLLHUP or POLLERR with nothing left to read.
    throw DeviceError(DeviceErrorKind::kIo, name_, "device closed (hang-up)");
  }
}

SerialPort SerialPort::Open(const std::string& path, int baud) {
  const speed_t speed = BaudConstant(baud, path);
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) ThrowErrno(DeviceErrorKind::kIo, path, "cannot open");
  SerialPort port(fd, path);  // closes fd if anything below throws
  termios t{};
  if (::tcgetattr(fd, &t) != 0) ThrowErrno(DeviceErrorKind::kIo, path, "not a serial port");
  t = RawTermios(t);
  if (::cfsetispeed(&t, speed) != 0 || ::cfsetospeed(&t, speed) != 0) {
    ThrowErrno(DeviceErrorKind::kIo, path, "cannot set the baud rate");
  }
  if (::tcsetattr(fd, TCSANOW, &t) != 0)
    ThrowErrno(DeviceErrorKind::kIo, path, "cannot configure the port");
  (void)::ioctl(fd, TIOCEXCL);  // a pseudo-terminal or a busy port may refuse it
  ::tcflush(fd, TCIOFLUSH);     // stale bytes from before this run
  return port;
}

SerialPort::SerialPort(SerialPort&& other) noexcept : link_(other.link_) {
  other.link_ = FdLink(-1, link_.Name());
}

SerialPort& SerialPort::operator=(SerialPort&& other) noexcept {
  if (this != &other) {
    if (link_.fd() >= 0) ::close(link_.fd());
    link_ = other.link_;
    other.link_ = FdLink(-1, link_.Name());
  }
  return *this;
}

SerialPort::~SerialPort() {
  if (link_.fd() >= 0) ::close(link_.fd());
}

PseudoTerminal::PseudoTerminal(PseudoTerminal&& other) noexcept
    : master_fd(std::exchange(other.master_fd, -1)),
      slave_fd(std::exchange(other.slave_fd, -1)),
      slave_path(std::move(other.slave_path)) {}

PseudoTerminal& PseudoTerminal::operator=(PseudoTerminal&& other) noexcept {
  if (this != &other) {
    if (master_fd >= 0) ::close(master_fd);
    if (slave_fd >= 0) ::close(slave_fd);
    master_fd = std::exchange(other.master_fd, -1);
    slave_fd = std::exchange(other.slave_fd, -1);
    slave_path = std::move(other.slave_path);
  }
  return *this;
}

PseudoTerminal::~PseudoTerminal() {
  if (master_fd >= 0) ::close(master_fd);
  if (slave_fd >= 0) ::close(slave_fd);
}

PseudoTerminal OpenPseudoTerminal() {
  termios raw{};
  cfmakeraw(&raw);
  raw = RawTermios(raw);
  cfsetispeed(&raw, B115200);
  cfsetospeed(&raw, B115200);
  PseudoTerminal pty;
  std::array<char, 256> name{};
  if (::openpty(&pty.master_fd, &pty.slave_fd, name.data(), &raw, nullptr) != 0) {
    ThrowErrno(DeviceErrorKind::kIo, "pseudo-terminal", "openpty failed");
  }
  pty.slave_path = name.data();
  for (const int fd : {pty.master_fd, pty.slave_fd}) {
    const int flags = ::fcntl(fd, F_GETFD);
    if (flags >= 0) ::fcntl(fd, F_SETFD, flags | FD_CLOEXEC);
  }
  const int flags = ::fcntl(pty.master_fd, F_GETFL);
  if (flags < 0 || ::fcntl(pty.master_fd, F_SETFL, flags | O_NONBLOCK) != 0) {
    ThrowErrno(DeviceErrorKind::kIo, pty.slave_path, "cannot make the master non-blocking");
  }
  return pty;
}

}  // namespace tippick
