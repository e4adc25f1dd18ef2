// halfcar: optimization-based design studies of half-car suspensions.
#include <exception>
#include <iostream>
#include <vector>

#include "cli/command.h"
#include "base/errors.h"
#include "base/version.h"

int main(int argc, char** argv) {
  using namespace halfcar;
  CLI::App app{
      "halfcar: random-road response, preview LQR control and design studies of a half car with "
      "hysteretic (Bouc-Wen) suspension springs"};
  app.set_version_flag("--version", std::string("halfcar ") + kVersion);
  app.require_subcommand(1);

  std::vector<Command> commands = {
      RegisterEvaluateCommand(app),
      RegisterFitCommand(app),
      RegisterSimulateCommand(app),
      RegisterRunCommand(app),
  };

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    // CLI11 returns 0 for --help/--version; usage errors are bad input.
    return code == 0 ? 0 : kExitInputError;
  }

  for (const auto& command : commands) {
    if (!command.app->parsed()) continue;
    try {
      return command.run();
    } catch (const InputError& e) {
      std::cerr << "halfcar " << command.app->get_name() << ": error: " << e.what() << "\n";
      return kExitInputError;
    } catch (const SolverError& e) {
      std::cerr << "halfcar " << command.app->get_name() << ": solver failed: " << e.what()
                << "\n";
      return kExitSolverError;
    } catch (const std::exception& e) {
      std::cerr << "halfcar " << command.app->get_name() << ": internal error: " << e.what()
                << "\n";
      return 1;
    }
  }
  return kExitInputError;
}
