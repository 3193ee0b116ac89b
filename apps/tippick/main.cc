// tippick: plan picks of objects with a gripper that cannot close.
// The CLI only parses, loads, calls the library and writes; see spec/cli.md.

#include <exception>
#include <iostream>
#include <new>

#include "commands.h"
#include "tippick/errors.h"

int main(int argc, char** argv) {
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
    std::cerr << "tippick: error: " << e.what() << " (see --help)\n";
    return kExitUsage;
  } catch (const tippick::InputError& e) {
    std::cerr << "tippick: error: " << e.what() << '\n';
    return e.kind() == tippick::InputErrorKind::kUnreadable ? kExitNoInput : kExitDataErr;
  } catch (const std::bad_alloc&) {
    std::cerr << "tippick: error: out of memory\n";
    return kExitInternal;
  } catch (const std::exception& e) {
    std::cerr << "tippick: error: internal error: " << e.what() << '\n';
    return kExitInternal;
  }
}
