#pragma once
// report.html, a study's report in one self-contained page (report/html_page.h): the study's
// name and description, what varied between which bounds and how it searched; the best design,
// the knee or each for_each optimum against the base design (variables and metrics, with the
// change in percent); the charts (study_charts.h), interactive: hovering a point shows its
// values, clicking a point of the front selects its row in the table; the evaluations table,
// sortable and filterable, with the failed rows and their reasons; the warnings, the
// verification table, and the provenance (version, the study as given, wall time, parallel,
// evaluation counts). Every number is the one in the folder's files, every quantity named
// with its unit.
#include <filesystem>
#include <string>

#include "report/chart_library.h"
#include "study/study_folder.h"

namespace halfcar {

// The page of a folder read by ReadStudyFolder.
std::string StudyReportHtml(const StudyFolder& folder, const ChartLibrary& library);

// Reads the folder and writes <dir>/report.html atomically; returns its path. Throws
// InputError for a folder that is not a study's (study_folder.h) or a file that cannot be
// written, InstallationError when the charting library is missing (nothing is written then).
std::filesystem::path WriteStudyReport(const std::filesystem::path& dir);

}  // namespace halfcar
