#pragma once
// Each subcommand registers its options on the parent app and returns the action to run once
// parsing succeeded. main() runs the chosen action and maps errors to exit codes. Under
// mpirun every rank parses the same command line; `run` and `simulate` use all ranks, the
// other commands run on rank 0 alone.
#include <exception>
#include <functional>
#include <string>

#include <CLI/CLI.hpp>

#include "base/task_executor.h"
#include "distributed/cluster.h"

namespace halfcar {

using CommandAction = std::function<int()>;

struct Command {
  CLI::App* app = nullptr;
  CommandAction run;
  bool uses_all_ranks = false;  // false: ranks other than 0 do nothing
};

Command RegisterEvaluateCommand(CLI::App& parent);
Command RegisterOutputsCommand(CLI::App& parent);
Command RegisterCompareCommand(CLI::App& parent);
Command RegisterFitCommand(CLI::App& parent);
Command RegisterSimulateCommand(CLI::App& parent, const Cluster& cluster);
Command RegisterRunCommand(CLI::App& parent, const Cluster& cluster);
Command RegisterReportCommand(CLI::App& parent);

// For a failure of this rank alone (rank 0 cannot print it): one line on stderr,
// "halfcar COMMAND: rank R: error: ...".
void PrintRankError(const std::string& command, const Cluster& cluster,
                    const std::exception_ptr& error);
// A rank other than 0 serving rank 0's tasks; a failure while serving would leave rank 0
// waiting, so it ends the whole job (exit 1) after saying why.
void ServeOrAbort(const std::string& command, const Cluster& cluster, TaskFunction function,
                  int threads);

}  // namespace halfcar
