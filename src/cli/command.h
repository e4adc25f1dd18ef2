#pragma once
// Each subcommand registers its options on the parent app and returns the action to run once
// parsing succeeded. main() runs the chosen action and maps errors to exit codes.
#include <functional>

#include <CLI/CLI.hpp>

namespace halfcar {

using CommandAction = std::function<int()>;

struct Command {
  CLI::App* app = nullptr;
  CommandAction run;
};

Command RegisterEvaluateCommand(CLI::App& parent);
Command RegisterFitCommand(CLI::App& parent);
Command RegisterSimulateCommand(CLI::App& parent);
Command RegisterRunCommand(CLI::App& parent);

}  // namespace halfcar
