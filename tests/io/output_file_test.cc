#include "tippick/io/output_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "tippick/errors.h"

namespace tippick {
namespace {

namespace fs = std::filesystem;

// A fresh folder under the system's temporary folder, removed at the end.
struct Folder {
  fs::path path;
  Folder() {
    std::string pattern = (fs::temp_directory_path() / "tippick-output-XXXXXX").string();
    REQUIRE(mkdtemp(pattern.data()) != nullptr);
    path = pattern;
  }
  ~Folder() {
    chmod(path.c_str(), 0700);
    std::error_code e;
    fs::remove_all(path, e);
  }
  std::vector<std::string> Names() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(path)) names.push_back(entry.path().filename().string());
    return names;
  }
};

std::string Slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST_CASE("An atomic write leaves the whole text and no temporary file", "[output]") {
  Folder dir;
  const fs::path target = dir.path / "a.txt";
  WriteFileAtomically(target.string(), std::string("first\n"));
  CHECK(Slurp(target) == "first\n");
  WriteFileAtomically(target.string(), [](std::ostream& out) {
    for (int i = 0; i < 100000; ++i) out << i << '\n';  // more than one buffer
  });
  std::ostringstream expected;
  for (int i = 0; i < 100000; ++i) expected << i << '\n';
  CHECK(Slurp(target) == expected.str());
  CHECK(dir.Names() == std::vector<std::string>{"a.txt"});
}

TEST_CASE("A failed atomic write keeps the old file and leaves no new one", "[output]") {
  Folder dir;
  const fs::path target = dir.path / "a.txt";
  WriteFileAtomically(target.string(), std::string("old\n"));
  SECTION("an exception while streaming") {
    CHECK_THROWS_AS(WriteFileAtomically(target.string(),
                                        [](std::ostream& out) {
                                          out << "half";
                                          throw std::runtime_error("stop");
                                        }),
                    std::runtime_error);
  }
  SECTION("one of several files cannot be written") {
    CHECK_THROWS_AS(WriteFilesAtomically({{target.string(), "new\n"}, {(dir.path / "no/b.txt").string(), "b\n"}}),
                    InputError);
  }
  CHECK(Slurp(target) == "old\n");
  CHECK(dir.Names() == std::vector<std::string>{"a.txt"});
}

TEST_CASE("An output that cannot be created names the path and the reason", "[output]") {
  Folder dir;
  const std::string target = (dir.path / "missing" / "a.txt").string();
  try {
    WriteFileAtomically(target, std::string("x"));
    FAIL("no exception");
  } catch (const InputError& e) {
    CHECK(e.kind() == InputErrorKind::kUnreadable);
    CHECK(std::string(e.what()) == target + ": cannot write: No such file or directory");
  }
  CHECK(dir.Names().empty());
}

TEST_CASE("A full device is a write error, not a short file", "[output]") {
  if (access("/dev/full", W_OK) != 0) {
    WARN("no writable /dev/full: skipped");
    return;
  }
  // /dev/full is not a regular file: it is written in place, and every write fails.
  CHECK_THROWS_AS(WriteFileAtomically("/dev/full", std::string("x")), InputError);
  CHECK_THROWS_AS(WriteFileAtomically("/dev/full", [](std::ostream& out) { out << std::string(1 << 20, 'x'); }),
                  InputError);
}

TEST_CASE("An old file keeps its permissions", "[output]") {
  Folder dir;
  const fs::path target = dir.path / "a.txt";
  WriteFileAtomically(target.string(), std::string("old\n"));
  REQUIRE(chmod(target.c_str(), 0640) == 0);
  WriteFileAtomically(target.string(), std::string("new\n"));
  struct stat info;
  REQUIRE(stat(target.c_str(), &info) == 0);
  CHECK((info.st_mode & 0777) == 0640);
  CHECK(Slurp(target) == "new\n");
}

TEST_CASE("SameFile compares existing files by identity, others by name", "[output]") {
  Folder dir;
  const fs::path a = dir.path / "a.txt";
  WriteFileAtomically(a.string(), std::string("a"));
  fs::create_symlink(a, dir.path / "link.txt");
  CHECK(SameFile(a.string(), (dir.path / "link.txt").string()));
  CHECK(SameFile(a.string(), (dir.path / "." / "a.txt").string()));
  CHECK(SameFile((dir.path / "new.txt").string(), (dir.path / "x" / ".." / "new.txt").string()));
  CHECK_FALSE(SameFile(a.string(), (dir.path / "new.txt").string()));
  CHECK_FALSE(SameFile((dir.path / "b.txt").string(), (dir.path / "new.txt").string()));
}

}  // namespace
}  // namespace tippick
