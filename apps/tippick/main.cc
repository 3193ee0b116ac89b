// tippick: plan picks of objects with a gripper that cannot close.
// The CLI only parses, loads, calls the library and writes; see spec/cli.md.

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <new>
#include <string>

#include "commands.h"
#include "tippick/errors.h"
#include "tippick/hardware/device_error.h"
#include "tippick/io/output_file.h"
#include "tippick/planning/printable.h"

namespace {

bool g_stderr_tty = false;  // set before the handlers are installed

// SIGINT, SIGTERM: remove the outputs being written, say so in one line, exit 128 +
// the signal. Only async-signal-safe calls (unlink, write, _exit): the OMPL searches and
// the MuJoCo trials cannot be polled, so the process ends from here (docs/decisions.md).
extern "C" void OnInterrupt(int sig) {
  tippick::RemovePendingOutputs();
  static const char kClear[] = "\r\033[K";  // over a progress bar
  static const char kInt[] = "tippick: interrupted (SIGINT)\n";
  static const char kTerm[] = "tippick: interrupted (SIGTERM)\n";
  ssize_t ignored = 0;
  if (g_stderr_tty) ignored = write(2, kClear, sizeof kClear - 1);
  if (sig == SIGINT) {
    ignored = write(2, kInt, sizeof kInt - 1);
  } else {
    ignored = write(2, kTerm, sizeof kTerm - 1);
  }
  (void)ignored;
  _exit(128 + sig);
}

void InstallInterruptHandlers() {
  g_stderr_tty = isatty(2);
  struct sigaction action {};
  action.sa_handler = OnInterrupt;
  sigemptyset(&action.sa_mask);
  sigaddset(&action.sa_mask, SIGINT);
  sigaddset(&action.sa_mask, SIGTERM);
  for (const int sig : {SIGINT, SIGTERM}) {
    struct sigaction old {};
    // A shell runs background jobs with SIGINT ignored; they stay so.
    if (sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    sigaction(sig, &action, nullptr);
  }
}

// Flushes stdout: a write error there (a full disk; a closed pipe is SIGPIPE, as for
// any tool) is exit 74 unless the command already failed with an error of its own.
int FinishStdout(int exit_code) {
  errno = 0;
  std::cout.flush();
  const bool failed = !std::cout || std::fflush(stdout) != 0 || std::ferror(stdout);
  if (!failed) return exit_code;
  const int error = errno;
  std::cerr << "tippick: error: stdout: write error" << (error ? std::string(": ") + std::strerror(error) : "")
            << '\n';
  return exit_code >= tippick::cli::kExitUsage ? exit_code : tippick::cli::kExitIoErr;
}

// An error message as printed: one line without control characters, whatever a
// library or a file put in it. Messages that escape file text themselves pass as
// they are (escaping them again would double their backslashes).
std::string ErrorLine(const std::string& what) {
  bool plain = tippick::IsValidUtf8(what);
  for (std::size_t i = 0; plain && i < what.size(); ++i) {
    const auto c = static_cast<unsigned char>(what[i]);
    const bool c1 = c == 0xC2 && i + 1 < what.size() && static_cast<unsigned char>(what[i + 1]) <= 0x9F;
    plain = c >= 0x20 && c != 0x7F && !c1;
  }
  return plain ? what : tippick::PrintableText(what);
}

}  // namespace

static int Run(int argc, char** argv) {
  using namespace tippick::cli;
  CLI::App app{"tippick: pick objects off a table with two fingers at a fixed distance"};
  app.name("tippick");
  app.set_version_flag("--version", TIPPICK_VERSION);
  app.require_subcommand(1);
  int exit_code = kExitOk;
  RegisterInspect(app, exit_code);
  RegisterPlan(app, exit_code);
  RegisterVerify(app, exit_code);
  RegisterRender(app, exit_code);
  RegisterTrajectory(app, exit_code);
  RegisterBench(app, exit_code);
  RegisterSimulate(app, exit_code);
  RegisterExecute(app, exit_code);
  RegisterArmSim(app, exit_code);
  try {
    app.parse(argc, argv);
    return exit_code;
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "tippick: error: " << ErrorLine(e.what()) << " (see --help)\n";
    return kExitUsage;
  } catch (const tippick::InputError& e) {
    std::cerr << "tippick: error: " << ErrorLine(e.what()) << '\n';
    return e.kind() == tippick::InputErrorKind::kUnreadable ? kExitNoInput : kExitDataErr;
  } catch (const tippick::DeviceError& e) {
    std::cerr << "tippick: error: " << e.what() << '\n';
    return e.kind() == tippick::DeviceErrorKind::kNotResponding ? kExitUnavailable : kExitIoErr;
  } catch (const std::bad_alloc&) {
    std::cerr << "tippick: error: out of memory\n";
    return kExitInternal;
  } catch (const std::exception& e) {
    std::cerr << "tippick: error: internal error: " << ErrorLine(e.what()) << '\n';
    return kExitInternal;
  }
}

int main(int argc, char** argv) {
  InstallInterruptHandlers();
  return FinishStdout(Run(argc, argv));
}
