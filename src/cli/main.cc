// halfcar: optimization-based design studies of half-car suspensions.
#include <cstdlib>
#include <exception>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "base/errors.h"
#include "base/version.h"
#include "cli/command.h"

namespace {

// Whether the launcher (if any) numbered this process rank 0, before MPI could say so.
bool LauncherRankIsZero() {
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"}) {
    if (const char* rank = std::getenv(name)) return std::string(rank) == "0";
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace halfcar;
  // Joins the MPI job when mpirun or srun started this process; otherwise one rank, no MPI.
  std::unique_ptr<Cluster> joined;
  try {
    joined = std::make_unique<Cluster>(&argc, &argv);
  } catch (const InstallationError& e) {
    // Every rank fails alike (the MPI plugin is missing); rank 0 says so.
    if (LauncherRankIsZero()) std::cerr << "halfcar: installation error: " << e.what() << "\n";
    return kExitInstallationError;
  }
  const Cluster& cluster = *joined;
  // Every rank sees the same command line and the same errors; rank 0 reports them.
  const bool root = cluster.rank() == 0;
  CLI::App app{
      "halfcar: random-road response, preview LQR control and design studies of a half car with "
      "hysteretic (Bouc-Wen) suspension springs"};
  app.set_version_flag("--version", std::string("halfcar ") + kVersion);
  app.require_subcommand(1);
  // Bad usage is one line naming the option, like every other input error.
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return std::string("halfcar: error: ") + e.what() + "\n";
  });

  std::vector<Command> commands = {
      RegisterEvaluateCommand(app),
      RegisterOutputsCommand(app),
      RegisterCompareCommand(app),
      RegisterFitCommand(app),
      RegisterSimulateCommand(app, cluster),
      RegisterRunCommand(app, cluster),
      RegisterReportCommand(app),
  };

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = root ? app.exit(e) : e.get_exit_code();
    // CLI11 returns 0 for --help/--version; usage errors are bad input.
    return code == 0 ? 0 : kExitInputError;
  }

  for (const auto& command : commands) {
    if (!command.app->parsed()) continue;
    if (!root && !command.uses_all_ranks) return 0;
    const std::string name = command.app->get_name();
    try {
      return command.run();
    } catch (const InputError& e) {
      if (root) std::cerr << "halfcar " << name << ": error: " << e.what() << "\n";
      return kExitInputError;
    } catch (const SolverError& e) {
      if (root) std::cerr << "halfcar " << name << ": solver failed: " << e.what() << "\n";
      return kExitSolverError;
    } catch (const InstallationError& e) {
      if (root) std::cerr << "halfcar " << name << ": installation error: " << e.what() << "\n";
      return kExitInstallationError;
    } catch (const std::exception& e) {
      if (root) std::cerr << "halfcar " << name << ": internal error: " << e.what() << "\n";
      return 1;
    }
  }
  return kExitInputError;
}
