#pragma once
// Reading an input file whole, bounded: the one way tippick opens a file it reads
// (objects, meshes, surfaces, scenes, arms, suites, plans, trajectories).

#include <cstdint>
#include <string>

namespace tippick {

/// The bytes of the regular file at `path`, at most `max_bytes` of them. The file is
/// opened without blocking and checked on the open descriptor, so that a FIFO is
/// refused rather than waited on and a device is never read without end. Throws
/// InputError(kUnreadable) "PATH: no such file", "PATH: is not a regular file (a
/// directory)" (a FIFO, a device), "PATH: cannot open: WHY"; InputError(kInvalidData)
/// "PATH: file is N bytes, over the limit of M bytes for WHAT" when it is larger,
/// even if it grows while read. `what` names the kind of file ("a plan file").
std::string ReadInputFile(const std::string& path, std::uintmax_t max_bytes, const char* what);

}  // namespace tippick
