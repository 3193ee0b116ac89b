#include "geometry/input_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <fstream>
#include <string>

#include "tippick/errors.h"

namespace tippick {
namespace {

using Catch::Matchers::Contains;

// The error ReadInputFile throws for `path`, with its kind.
std::string ErrorOf(const std::string& path, std::uintmax_t max_bytes, InputErrorKind* kind) {
  try {
    ReadInputFile(path, max_bytes, "a test file");
  } catch (const InputError& e) {
    *kind = e.kind();
    return e.what();
  }
  return "";
}

struct TempFolder {
  std::string path;
  TempFolder() {
    char name[] = "/tmp/tippick_input_file_XXXXXX";
    path = mkdtemp(name);
  }
  ~TempFolder() { std::system(("rm -rf '" + path + "'").c_str()); }
};

TEST_CASE("ReadInputFile returns a regular file's bytes, NUL and non-UTF-8 bytes included", "[input_file]") {
  TempFolder tmp;
  const std::string path = tmp.path + "/a.bin";
  const std::string bytes("a\0b\xff\n", 5);
  std::ofstream(path, std::ios::binary) << bytes;
  CHECK(ReadInputFile(path, 5, "a test file") == bytes);
  CHECK(ReadInputFile(path, 1000, "a test file") == bytes);
  InputErrorKind kind{};
  CHECK(ErrorOf(path, 4, &kind) == path + ": file is 5 bytes, over the limit of 4 bytes for a test file");
  CHECK(kind == InputErrorKind::kInvalidData);
}

TEST_CASE("ReadInputFile says what a path that is not a regular file is, and does not wait on a FIFO",
          "[input_file]") {
  TempFolder tmp;
  InputErrorKind kind{};
  CHECK(ErrorOf(tmp.path + "/missing", 100, &kind) == tmp.path + "/missing: no such file");
  CHECK(kind == InputErrorKind::kUnreadable);
  CHECK(ErrorOf(tmp.path, 100, &kind) == tmp.path + ": is not a regular file (a directory)");
  CHECK(kind == InputErrorKind::kUnreadable);
  const std::string fifo = tmp.path + "/fifo";
  REQUIRE(mkfifo(fifo.c_str(), 0600) == 0);
  // No writer ever opens it: a blocking open would hang here.
  CHECK(ErrorOf(fifo, 100, &kind) == fifo + ": is not a regular file (a FIFO)");
  CHECK(kind == InputErrorKind::kUnreadable);
  CHECK(ErrorOf("/dev/zero", 100, &kind) == "/dev/zero: is not a regular file (a device)");
  CHECK(kind == InputErrorKind::kUnreadable);
  CHECK_THAT(ErrorOf(tmp.path + "/missing/below", 100, &kind), Contains("no such file"));
}

}  // namespace
}  // namespace tippick
