#include "report/output_reference.h"

#include <sstream>

#include "solver/output_table.h"

namespace halfcar {

namespace {

const char* KindName(OutputKind kind) {
  switch (kind) {
    case OutputKind::kNumber: return "number";
    case OutputKind::kCount: return "count";
    case OutputKind::kLabel: return "label";
    case OutputKind::kMatrix: return "matrix";
  }
  return "?";
}

}  // namespace

nlohmann::json OutputTableToJson() {
  nlohmann::json rows = nlohmann::json::array();
  for (const OutputDeclaration& d : OutputTable()) {
    nlohmann::json commands = nlohmann::json::array();
    if (d.commands & kEvaluate) commands.push_back("evaluate");
    if (d.commands & kSimulate) commands.push_back("simulate");
    nlohmann::json row = {{"name", d.pointer},
                          {"unit", d.unit},
                          {"label", d.label},
                          {"description", d.description},
                          {"commands", commands},
                          {"differentiable", d.differentiable},
                          {"kind", KindName(d.kind)},
                          {"controlled_only", d.controlled_only}};
    if (d.kind == OutputKind::kLabel) {
      row["labels"] = nlohmann::json::array();
      for (std::string_view label : d.labels) row["labels"].push_back(label);
    }
    if (d.kind == OutputKind::kMatrix) row["shape"] = {d.rows, d.columns};
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string OutputTableMarkdown(unsigned command) {
  // Exact derivatives are evaluate's (evaluate --gradient, a study's gradients).
  const bool derivatives = command == kEvaluate;
  std::ostringstream md;
  md << "| output | unit | meaning |" << (derivatives ? " exact derivative |" : "") << "\n";
  md << "|---|---|---|" << (derivatives ? "---|" : "") << "\n";
  for (const OutputDeclaration& d : OutputTable()) {
    if (!(d.commands & command)) continue;
    std::string meaning(d.description);
    if (d.kind == OutputKind::kLabel) {
      meaning += ": one of";
      for (size_t i = 0; i < d.labels.size(); ++i) {
        meaning += (i ? ", \"" : " \"") + std::string(d.labels[i]) + "\"";
      }
    }
    if (d.controlled_only) meaning += " (preview_lqr only)";
    // A '|' would end the cell.
    for (size_t at = meaning.find('|'); at != std::string::npos; at = meaning.find('|', at + 2)) {
      meaning.insert(at, "\\");
    }
    md << "| `" << d.pointer << "` | " << (d.unit.empty() ? "–" : std::string(d.unit)) << " | "
       << meaning << " |";
    if (derivatives) md << " " << (d.differentiable ? "yes" : "no") << " |";
    md << "\n";
  }
  return md.str();
}

}  // namespace halfcar
