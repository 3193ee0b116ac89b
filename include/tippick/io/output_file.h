#pragma once
/// Output files written atomically: the text goes to a temporary file beside the
/// target (created exclusively), is flushed, fsync'd and closed, and only then renamed
/// over the target. On any failure the temporary file is removed and the target, new
/// or old, is untouched. docs/spec/cli.md, "Outputs".

#include <functional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace tippick {

/// Writes `text` to `path` atomically. Throws InputError(kUnreadable) "PATH: cannot
/// write: REASON" (REASON the errno text) when it cannot; then no new file is left.
/// A target that exists and is not a regular file (/dev/stdout, a FIFO) is written in
/// place: there is nothing to rename over.
void WriteFileAtomically(const std::string& path, const std::string& text);

/// As above, with the contents streamed into the temporary file by `write`, so that a
/// large output is never held whole in memory. An exception from `write` removes the
/// temporary file and is passed on.
void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

/// Several files (path, text) as one output: every one is written to its temporary
/// file before the first is renamed, so that a failure while writing leaves none.
void WriteFilesAtomically(const std::vector<std::pair<std::string, std::string>>& files);

/// Removes every temporary file being written now. Async-signal-safe (unlink only):
/// for a signal handler that ends the process.
void RemovePendingOutputs() noexcept;

/// Whether two paths name the same file: std::filesystem::equivalent when both exist,
/// else the same absolute path, normalized (so an output not yet written is compared
/// with an input, or another output, by name).
bool SameFile(const std::string& a, const std::string& b);

}  // namespace tippick
