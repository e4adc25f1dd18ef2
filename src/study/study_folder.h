#pragma once
// A study's output folder read back for its report (study_report.h) and its charts
// (study_charts.h): summary.json, evaluations.csv and the other CSV files the run wrote, and
// verification.csv when the designs were verified by Monte Carlo. The report is made from the
// folder alone, so `halfcar report DIR` rebuilds it after the run.
//
// evaluations.csv is read as a stream, never whole: a sweep may have 10^6 rows. What the
// report keeps of it is bounded: the table holds every row while their text stays within
// kReportTableBytes, else every failed row, the rows of the designs the report marks (best,
// knee, front, optima) and an even sample of the others; the Pareto chart's cloud of all
// evaluations holds at most kReportCloudPoints.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "report/csv_table.h"

namespace halfcar {

inline constexpr size_t kReportTableBytes = 3'000'000;
inline constexpr size_t kReportCloudPoints = 20'000;

struct StudyFolder {
  std::filesystem::path dir;
  nlohmann::json summary;        // summary.json
  nlohmann::json study;          // its study document's `study` block ({} if none)
  std::string kind;              // sweep, optimize, pareto
  std::vector<std::string> fixed_paths;     // the for_each path, if any
  std::vector<std::string> variable_paths;  // the study's variables
  std::vector<std::string> objectives;      // the objectives' metrics
  std::vector<std::string> constraints;     // the constraints' metrics

  // evaluations.csv: its header, how many rows it has and how many failed.
  std::vector<std::string> header;
  long evaluations = 0, failed = 0;
  // The rows the report's table holds, in file order (all of them unless `sampled`).
  std::vector<std::vector<std::string>> table_rows;
  bool sampled = false;
  // The designs the report marks, by DesignKey: their first successful row.
  std::map<std::string, std::vector<std::string>> marked;
  // Pareto studies: evaluation number and the objectives' values of every successful row
  // (at most kReportCloudPoints of them, evenly spaced; `cloud_sampled` says so).
  std::vector<std::vector<std::string>> cloud;
  bool cloud_sampled = false;

  // The other CSV files by stem (pareto, pareto_knee, convergence, optimum, the figures,
  // verification), as written.
  std::map<std::string, CsvTable> tables;

  // The column of evaluations.csv named `name`, if any.
  std::optional<size_t> Column(const std::string& name) const;
  const CsvTable* Table(const std::string& stem) const;
};

// What names a design in the folder's tables: the text of its fixed (for_each) and variable
// values, as the CSV files write them, joined by a unit separator.
std::string DesignKey(const std::vector<std::string>& values);

// Reads the folder. Throws InputError naming the file when summary.json or evaluations.csv
// is missing or malformed (file:line for a CSV row of the wrong length), or the folder is none
// a study wrote.
StudyFolder ReadStudyFolder(const std::filesystem::path& dir);

}  // namespace halfcar
