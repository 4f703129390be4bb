// continuum-plan: command-line front end of continuum-planner. One subcommand per verb; see
// `continuum-plan --help` and README.md for the exit codes.
#include <csignal>
#include <exception>
#include <iostream>

#include "cli_common.hpp"
#include "continuum/common/error.hpp"

int main(int argc, char** argv) {
  // Past a file-size limit (ulimit -f) a write fails with EFBIG like a full disk's ENOSPC, and
  // the writers remove their temporary file, instead of the process dying of SIGXFSZ midway.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{
      "continuum-plan: smooth path planning for 3-section continuum arms (SI units: metres, "
      "seconds)\n"
      "Exit codes: 0 ok, 1 internal error, 2 bad input, 3 not converged / planning failed, "
      "4 dynamic simulation failure (DSF)"};
  app.require_subcommand(1);
  cli::Context context;
  app.add_option("--arm", context.arm_file,
                 "arm parameters as JSON (keys of docs/arm_model.md; default: built-in arm)")
      ->check(CLI::ExistingFile);

  cli::registerFk(app, context);
  cli::registerIk(app, context);
  cli::registerDemo(app, context);
  cli::registerTrace(app, context);
  cli::registerValidate(app, context);
  cli::registerRetime(app, context);
  cli::registerScenarios(app, context);
  cli::registerReproduce(app, context);
  cli::registerView(app, context);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help: usage on stdout, exit 0
    std::cerr << "continuum-plan: error: " << e.what() << '\n';
    return cli::kExitBadInput;
  }
  try {
    return context.action ? context.action() : cli::kExitBadInput;
  } catch (const continuum::InputError& e) {
    std::cerr << "continuum-plan: error: " << e.what() << '\n';
    return cli::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "continuum-plan: internal error: " << e.what() << '\n';
    return cli::kExitInternal;
  }
}
