#pragma once
// Designs side by side (`halfcar compare`, Python's halfcar.compare): the main ride measures
// of each (ISO 2631-1 comfort at every place, body heave acceleration, dynamic load
// coefficients, working space, rms strokes, tyre deflections and control forces), with each
// one's change in percent against the first. Every measure is a row of the output table
// (solver/output_table.h), named, labelled and unit'd by it.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "report/csv_table.h"

namespace halfcar {

// What one input to compare holds, as a document of evaluate's shape: a design spec is
// evaluated (its relative files resolved against `base_dir`); an evaluate result is taken as
// it is; a simulate result gives its Monte Carlo values. A study or fit spec is an InputError
// naming `where`.
nlohmann::json ComparableDocument(const nlohmann::json& document, const std::string& base_dir,
                                  const std::string& where);
// The same for a file: a JSON file as above, or a study's results folder (its
// best_design.json, evaluated).
nlohmann::json ComparableFile(const std::string& path);

struct ComparisonRow {
  std::string pointer;  // the output's JSON Pointer
  std::string label;    // the output table's label ("rms front suspension stroke")
  std::string unit;
  std::vector<std::optional<double>> values;  // one per document (none: it lacks the output)
};

// The rows of the measures any of `documents` has, in the output table's order (places: cg,
// then the points in order of first appearance).
std::vector<ComparisonRow> CompareMeasures(const std::vector<nlohmann::json>& documents);

// The change of `value` against `first` in percent; none without both or for a first of 0.
std::optional<double> PercentChange(const std::optional<double>& first,
                                    const std::optional<double>& value);

// The table as Markdown: measure, unit, then each document's value (4 significant digits),
// the later ones with their change against the first ("0.6512 (-12.3 %)"); "–" where a
// document lacks the measure.
std::string ComparisonMarkdown(const std::vector<std::string>& names,
                               const std::vector<ComparisonRow>& rows);
// The table as CSV: output, label, unit, then per document its value (full precision) and,
// after the first, "<name> change [%]".
CsvTable ComparisonCsv(const std::vector<std::string>& names, const std::vector<ComparisonRow>& rows);

}  // namespace halfcar
