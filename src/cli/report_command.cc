// halfcar report DIR: report.html of a study's output folder, from the folder's files.
#include <iostream>

#include "cli/command.h"
#include "study/study_report.h"

namespace halfcar {

Command RegisterReportCommand(CLI::App& parent) {
  auto dir = std::make_shared<std::string>();
  CLI::App* app = parent.add_subcommand(
      "report",
      "Write report.html into a study's output folder from the files the run left there "
      "(summary.json, evaluations.csv, the figures' CSV files, verification.csv): one "
      "self-contained page with the study, the chosen designs against the base design, "
      "interactive charts and the evaluations table (docs/studies.md, \"The report\").");
  app->add_option("dir", *dir, "the study's output folder (halfcar run --out DIR)")->required();
  return {app, [dir] {
            std::cout << "halfcar report: " << WriteStudyReport(*dir).string() << "\n";
            return 0;
          }};
}

}  // namespace halfcar
