#include "geometry/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "tippick/errors.h"

namespace tippick {
namespace {

// Closes the descriptor on every way out.
class Descriptor {
 public:
  explicit Descriptor(int fd) : fd_(fd) {}
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  ~Descriptor() {
    if (fd_ >= 0) close(fd_);
  }
  int get() const { return fd_; }

 private:
  int fd_;
};

// What a path that is not a regular file is, for the message.
const char* KindOf(mode_t mode) {
  if (S_ISDIR(mode)) return " (a directory)";
  if (S_ISFIFO(mode)) return " (a FIFO)";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return " (a device)";
  if (S_ISSOCK(mode)) return " (a socket)";
  return "";
}

[[noreturn]] void TooLarge(const std::string& path, std::uintmax_t size, std::uintmax_t max_bytes, const char* what,
                           bool at_least) {
  ThrowInvalidData(path + ": file is " + (at_least ? "more than " : "") + std::to_string(size) +
                   " bytes, over the limit of " + std::to_string(max_bytes) + " bytes for " + what);
}

}  // namespace

std::string ReadInputFile(const std::string& path, std::uintmax_t max_bytes, const char* what) {
  // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer.
  const Descriptor fd(open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY));
  if (fd.get() < 0) {
    const int error = errno;
    if (error == ENOENT) ThrowUnreadable(path + ": no such file");
    ThrowUnreadable(path + ": cannot open: " + std::strerror(error));
  }
  struct stat info {};
  if (fstat(fd.get(), &info) != 0) ThrowUnreadable(path + ": cannot read: " + std::strerror(errno));
  if (!S_ISREG(info.st_mode)) ThrowUnreadable(path + ": is not a regular file" + KindOf(info.st_mode));
  const std::uintmax_t size = static_cast<std::uintmax_t>(info.st_size);
  if (size > max_bytes) TooLarge(path, size, max_bytes, what, false);
  const int flags = fcntl(fd.get(), F_GETFL);
  if (flags >= 0) fcntl(fd.get(), F_SETFL, flags & ~O_NONBLOCK);
  // One buffer of the file's size; read on past it only as far as the cap, so that a
  // file that grows while read still meets it.
  std::string bytes;
  bytes.reserve(static_cast<std::size_t>(size));
  std::vector<char> chunk(1 << 16);
  while (true) {
    const ssize_t got = read(fd.get(), chunk.data(), chunk.size());
    if (got < 0) {
      if (errno == EINTR) continue;
      ThrowUnreadable(path + ": cannot read: " + std::strerror(errno));
    }
    if (got == 0) break;
    if (bytes.size() + static_cast<std::size_t>(got) > max_bytes) TooLarge(path, max_bytes, max_bytes, what, true);
    bytes.append(chunk.data(), static_cast<std::size_t>(got));
  }
  return bytes;
}

}  // namespace tippick
