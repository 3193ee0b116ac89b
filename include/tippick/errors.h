#pragma once
/// Typed errors: bad user input (InputError) and internal failures (InternalError).
/// Planning outcomes (infeasible, timeout) are values, never exceptions.

#include <stdexcept>
#include <string>

namespace tippick {

/// What kind of input problem an InputError reports; the CLI maps it to an exit code.
enum class InputErrorKind {
  kInvalidData,  ///< malformed or impossible data (exit 65)
  kUnreadable,   ///< a file that is missing or cannot be read (exit 66)
};

/// Bad user input. what() is one line: "FILE: what is wrong" when a file is known.
class InputError : public std::runtime_error {
 public:
  InputError(InputErrorKind kind, const std::string& message)
      : std::runtime_error(message), kind_(kind) {}
  InputErrorKind kind() const { return kind_; }

 private:
  InputErrorKind kind_;
};

/// Throws InputError(kInvalidData, message).
[[noreturn]] inline void ThrowInvalidData(const std::string& message) {
  throw InputError(InputErrorKind::kInvalidData, message);
}

/// Throws InputError(kUnreadable, message).
[[noreturn]] inline void ThrowUnreadable(const std::string& message) {
  throw InputError(InputErrorKind::kUnreadable, message);
}

/// A failure of tippick itself, not of its input: a result that breaks an invariant
/// the library guarantees (a search's path that does not replay, a finished plan that
/// fails its own verification). The CLI reports it as an internal error (exit 70).
class InternalError : public std::logic_error {
 public:
  explicit InternalError(const std::string& message) : std::logic_error(message) {}
};

}  // namespace tippick
