#include "report/comparison.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "base/errors.h"
#include "base/number_text.h"
#include "report/documents.h"
#include "solver/output_table.h"
#include "spec/json_pointer.h"
#include "spec/json_reader.h"

namespace halfcar {

namespace {

// The measures, in this order.
constexpr OutputId kMeasures[] = {
    OutputId::kTotalValue,           OutputId::kHeaveAcceleration,
    OutputId::kDynamicLoadCoefficient, OutputId::kExceedanceProbability,
    OutputId::kBumpStopHitsPerKm,    OutputId::kSuspensionStroke,
    OutputId::kTyreDeflection,       OutputId::kControlForce,
};

std::string_view Placeholder(OutputScope scope) {
  switch (scope) {
    case OutputScope::kOne: return "";
    case OutputScope::kAxle:
    case OutputScope::kRattleAxle: return "<axle>";
    case OutputScope::kPlace: return "<place>";
    case OutputScope::kPoint: return "<point>";
  }
  return "";
}

// The instances of a row the documents have: the keys of the object at the placeholder.
std::vector<std::string> Instances(const OutputDeclaration& d, const std::vector<nlohmann::json>& documents) {
  const std::string_view placeholder = Placeholder(d.scope);
  if (placeholder.empty()) return {""};
  std::vector<std::string> out;
  if (d.scope == OutputScope::kAxle || d.scope == OutputScope::kRattleAxle) out = {"front", "rear"};
  if (d.scope == OutputScope::kPlace) out = {"cg"};
  const std::string head(d.pointer.substr(0, d.pointer.find(placeholder) - 1));  // "/comfort"
  for (const nlohmann::json& doc : documents) {
    const std::optional<nlohmann::json::json_pointer> at =
        head.empty() ? std::nullopt : std::optional(nlohmann::json::json_pointer(head));
    if (!at || !doc.contains(*at) || !doc.at(*at).is_object()) continue;
    for (const auto& [key, value] : doc.at(*at).items()) {
      if (std::find(out.begin(), out.end(), key) == out.end()) out.push_back(key);
    }
  }
  return out;
}

std::string Fill(std::string_view pattern, std::string_view placeholder, const std::string& name) {
  std::string out(pattern);
  if (placeholder.empty()) return out;
  out.replace(out.find(placeholder), placeholder.size(), name);
  return out;
}

std::string Significant(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", v);
  return text;
}

}  // namespace

nlohmann::json ComparableDocument(const nlohmann::json& document, const std::string& base_dir,
                                  const std::string& where) {
  if (!document.is_object()) {
    throw InputError(where + ": not a design spec or a result (expected a JSON object)");
  }
  if (document.contains("rms")) return document;  // an evaluate or simulate result
  if (document.contains("study")) {
    throw InputError(where + ": a study, not a design: compare its results folder or its "
                             "best_design.json");
  }
  if (document.contains("loops")) {
    throw InputError(where + ": a fit spec, not a design: compare a design whose axles take the "
                             "fit with \"from_fit\"");
  }
  return EvaluateDocument(document, base_dir);
}

nlohmann::json ComparableFile(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    const fs::path best = fs::path(path) / "best_design.json";
    if (!IsRegularFile(best.string())) {
      throw InputError(path + ": a folder without best_design.json (expected a design spec, a "
                              "result of evaluate or simulate, or a study's results folder with a "
                              "best design)");
    }
    return ComparableDocument(ReadJsonFile(best.string()), path, best.string());
  }
  return ComparableDocument(ReadJsonFile(path), fs::path(path).parent_path().string(), path);
}

std::vector<ComparisonRow> CompareMeasures(const std::vector<nlohmann::json>& documents) {
  std::vector<ComparisonRow> rows;
  for (const OutputId id : kMeasures) {
    const OutputDeclaration& d = DeclarationOf(id);
    for (const std::string& instance : Instances(d, documents)) {
      ComparisonRow row;
      row.pointer = Fill(d.pointer, Placeholder(d.scope), instance);
      row.label = OutputLabel(d, instance);
      row.unit = std::string(d.unit);
      bool any = false;
      for (const nlohmann::json& doc : documents) {
        const std::optional<double> v = ReadMetric(doc, row.pointer);
        row.values.push_back(v);
        any = any || v.has_value();
      }
      if (any) rows.push_back(std::move(row));
    }
  }
  return rows;
}

std::optional<double> PercentChange(const std::optional<double>& first,
                                    const std::optional<double>& value) {
  if (!first || !value || *first == 0) return std::nullopt;
  return 100.0 * (*value - *first) / *first;
}

std::string ComparisonMarkdown(const std::vector<std::string>& names,
                               const std::vector<ComparisonRow>& rows) {
  // A name with "|" would break the table; Markdown escapes it.
  const auto cell = [](const std::string& text) {
    std::string out;
    for (char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
    return out;
  };
  std::string out = "| measure | unit |";
  for (const std::string& n : names) out += " " + cell(n) + " |";
  out += "\n|---|---|";
  for (size_t i = 0; i < names.size(); ++i) out += "---:|";
  out += "\n";
  for (const ComparisonRow& r : rows) {
    out += "| " + cell(r.label) + " | " + cell(r.unit) + " |";
    for (size_t i = 0; i < r.values.size(); ++i) {
      if (!r.values[i]) {
        out += " – |";
        continue;
      }
      out += " " + Significant(*r.values[i]);
      if (i > 0) {
        const std::optional<double> change = PercentChange(r.values[0], r.values[i]);
        char text[32];
        if (change) std::snprintf(text, sizeof text, " (%+.1f %%)", *change);
        out += change ? text : " (–)";
      }
      out += " |";
    }
    out += "\n";
  }
  return out;
}

CsvTable ComparisonCsv(const std::vector<std::string>& names, const std::vector<ComparisonRow>& rows) {
  CsvTable t;
  t.header = {"output", "label", "unit"};
  for (size_t i = 0; i < names.size(); ++i) {
    t.header.push_back(names[i]);
    if (i > 0) t.header.push_back(names[i] + " change [%]");
  }
  for (const ComparisonRow& r : rows) {
    std::vector<std::string> row = {r.pointer, r.label, r.unit};
    for (size_t i = 0; i < r.values.size(); ++i) {
      row.push_back(r.values[i] ? FormatNumber(*r.values[i]) : "");
      if (i > 0) {
        const std::optional<double> change = PercentChange(r.values[0], r.values[i]);
        row.push_back(change ? FormatNumber(*change) : "");
      }
    }
    t.AddRow(std::move(row));
  }
  return t;
}

}  // namespace halfcar
