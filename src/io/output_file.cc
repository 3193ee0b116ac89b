#include "tippick/io/output_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <streambuf>

#include "tippick/errors.h"

namespace tippick {
namespace {

// The temporary files being written, for RemovePendingOutputs in a signal handler: a
// fixed table (no allocation), a slot's path complete before its state says so.
constexpr int kSlots = 16;
constexpr std::size_t kPathBytes = 4096;
enum SlotState : int { kFree = 0, kFilling = 1, kActive = 2 };
struct Slot {
  std::atomic<int> state{kFree};
  char path[kPathBytes];
};
Slot g_slots[kSlots];
std::atomic<unsigned> g_counter{0};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler reads the slots");

[[noreturn]] void Fail(const std::string& path, int error) {
  ThrowUnreadable(path + ": cannot write: " + std::strerror(error));
}

// A slot holding `temp`, or -1 when the table is full.
int Register(const std::string& temp) {
  for (int i = 0; i < kSlots; ++i) {
    int expected = kFree;
    if (g_slots[i].state.compare_exchange_strong(expected, kFilling)) {
      std::memcpy(g_slots[i].path, temp.c_str(), temp.size() + 1);
      g_slots[i].state.store(kActive);
      return i;
    }
  }
  return -1;
}

void Unregister(int slot) {
  if (slot >= 0) g_slots[slot].state.store(kFree);
}

// One output being written: a temporary file beside the target, renamed over it by
// Commit; removed by the destructor unless committed. A target that exists and is not
// a regular file is written in place.
class PendingFile {
 public:
  explicit PendingFile(const std::string& target) : target_(target) {
    struct stat info;
    const bool exists = stat(target.c_str(), &info) == 0;
    if (exists && !S_ISREG(info.st_mode)) {
      if (S_ISDIR(info.st_mode)) Fail(target, EISDIR);
      fd_ = open(target.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
      if (fd_ < 0) Fail(target, errno);
      return;
    }
    const std::filesystem::path p(target);
    const std::string dir = p.has_parent_path() ? p.parent_path().string() : ".";
    for (int attempt = 0; fd_ < 0; ++attempt) {
      temp_ = dir + "/." + p.filename().string() + "." + std::to_string(getpid()) + "-" +
              std::to_string(g_counter.fetch_add(1)) + ".tmp";
      if (temp_.size() >= kPathBytes) Fail(target, ENAMETOOLONG);
      slot_ = Register(temp_);  // before the file exists, so that a signal finds it
      if (slot_ < 0) Fail(target, EMFILE);
      fd_ = open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
      if (fd_ >= 0) break;
      const int error = errno;
      Unregister(slot_);
      slot_ = -1;
      if (error != EEXIST || attempt > 100) Fail(target, error);
    }
    created_ = true;
    if (exists) fchmod(fd_, info.st_mode & 07777);  // keep an old file's permissions
  }

  PendingFile(const PendingFile&) = delete;
  PendingFile& operator=(const PendingFile&) = delete;

  ~PendingFile() {
    if (fd_ >= 0) close(fd_);
    if (created_) unlink(temp_.c_str());
    Unregister(slot_);
  }

  // Writes all of [data, data + size); false with errno set when it cannot.
  bool Write(const char* data, std::size_t size) {
    while (size > 0) {
      const ssize_t n = write(fd_, data, size);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        if (n == 0) errno = EIO;
        return false;
      }
      data += n;
      size -= static_cast<std::size_t>(n);
    }
    return true;
  }

  [[noreturn]] void Throw(int error) const { Fail(target_, error); }

  // Flushes the file to disk, closes it and renames it over the target.
  void Finish() {
    if (!created_) {  // written in place
      const int rc = close(fd_);
      fd_ = -1;
      if (rc != 0) Throw(errno);
      return;
    }
    if (fsync(fd_) != 0) Throw(errno);
    const int rc = close(fd_);
    fd_ = -1;
    if (rc != 0) Throw(errno);
  }

  void Rename() {
    if (!created_) return;
    if (rename(temp_.c_str(), target_.c_str()) != 0) Throw(errno);
    created_ = false;
    Unregister(slot_);
    slot_ = -1;
    // Make the rename itself durable; the new file is in place whatever this says.
    const std::filesystem::path p(target_);
    const int dir = open(p.has_parent_path() ? p.parent_path().c_str() : ".", O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dir >= 0) {
      fsync(dir);
      close(dir);
    }
  }

 private:
  std::string target_;
  std::string temp_;
  int fd_ = -1;
  int slot_ = -1;
  bool created_ = false;  // temp_ exists and is ours
};

// A stream buffer onto a PendingFile; remembers the first write error's errno.
class PendingBuf : public std::streambuf {
 public:
  explicit PendingBuf(PendingFile& file) : file_(file), buffer_(new char[kSize]) { setp(buffer_.get(), buffer_.get() + kSize); }
  int error() const { return error_; }

 protected:
  int_type overflow(int_type c) override {
    if (!Drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return Drain() ? 0 : -1; }

 private:
  static constexpr std::size_t kSize = 1 << 16;
  bool Drain() {
    if (error_ != 0) return false;
    if (!file_.Write(pbase(), static_cast<std::size_t>(pptr() - pbase()))) {
      error_ = errno;
      return false;
    }
    setp(buffer_.get(), buffer_.get() + kSize);
    return true;
  }
  PendingFile& file_;
  std::unique_ptr<char[]> buffer_;
  int error_ = 0;
};

void WriteAll(PendingFile& file, const std::string& text) {
  if (!file.Write(text.data(), text.size())) file.Throw(errno);
  file.Finish();
}

}  // namespace

void WriteFileAtomically(const std::string& path, const std::string& text) {
  PendingFile file(path);
  WriteAll(file, text);
  file.Rename();
}

void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  PendingFile file(path);
  {
    PendingBuf buf(file);
    std::ostream out(&buf);
    write(out);
    out.flush();
    if (buf.error() != 0) file.Throw(buf.error());
    if (!out) file.Throw(EIO);
  }
  file.Finish();
  file.Rename();
}

void WriteFilesAtomically(const std::vector<std::pair<std::string, std::string>>& files) {
  std::vector<std::unique_ptr<PendingFile>> pending;
  for (const auto& [path, text] : files) {
    pending.push_back(std::make_unique<PendingFile>(path));
    WriteAll(*pending.back(), text);
  }
  for (const auto& file : pending) file->Rename();
}

void RemovePendingOutputs() noexcept {
  for (Slot& slot : g_slots) {
    if (slot.state.load() == kActive) unlink(slot.path);
  }
}

bool SameFile(const std::string& a, const std::string& b) {
  namespace fs = std::filesystem;
  std::error_code ea, eb;
  if (fs::exists(a, ea) && fs::exists(b, eb)) {
    std::error_code e;
    const bool same = fs::equivalent(a, b, e);
    if (!e) return same;
  }
  const auto normal = [](const std::string& path) {
    std::error_code e;
    const fs::path absolute = fs::absolute(path, e);
    if (e) return fs::path(path).lexically_normal();
    const fs::path canonical = fs::weakly_canonical(absolute, e);
    return e ? absolute.lexically_normal() : canonical;
  };
  return normal(a) == normal(b);
}

}  // namespace tippick
