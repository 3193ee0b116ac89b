#pragma once
// SIGINT and SIGTERM for commands that drive hardware (execute, armsim): instead of
// ending the process from the handler (main.cc), the signal is stored and the command's
// loop stops the motors, writes what it must and returns 128 + the signal.

#include <signal.h>

#include <atomic>

namespace tippick::cli {

/// The signal that arrived, 0 while none has.
inline std::atomic<int>& StopSignal() {
  static std::atomic<int> signal_number{0};
  return signal_number;
}

extern "C" inline void OnStopSignal(int sig) { StopSignal().store(sig); }

/// Replaces main.cc's handlers of SIGINT and SIGTERM (a signal a shell set to be
/// ignored stays ignored) and returns the flag they set.
inline const std::atomic<int>& InstallCooperativeStop() {
  static_assert(std::atomic<int>::is_always_lock_free, "the handler stores into it");
  struct sigaction action {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  for (const int sig : {SIGINT, SIGTERM}) {
    struct sigaction old {};
    if (sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    sigaction(sig, &action, nullptr);
  }
  return StopSignal();
}

}  // namespace tippick::cli
