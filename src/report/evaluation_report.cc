#include "report/evaluation_report.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "base/number_text.h"
#include "base/version.h"
#include "spec/design_pointer.h"
#include "spec/scenario_metric.h"

namespace halfcar {

namespace {

// The pointer with `suffix` on its first token.
std::string WithSuffix(const std::string& pointer, std::string_view suffix) {
  if (suffix.empty()) return pointer;
  const size_t end = pointer.find('/', 1);
  std::string out = pointer.substr(0, end) + std::string(suffix);
  if (end != std::string::npos) out += pointer.substr(end);
  return out;
}

// The node at `pointer` below `root`, objects created on the way (a point named "12" is an
// object key, never an array index).
nlohmann::json& NodeAt(nlohmann::json& root, const std::string& pointer) {
  nlohmann::json* node = &root;
  size_t start = 1;
  while (start <= pointer.size()) {
    const size_t end = std::min(pointer.find('/', start), pointer.size());
    node = &(*node)[pointer.substr(start, end - start)];
    start = end + 1;
  }
  return *node;
}

bool Accepts(const EntryFilter& keep, const OutputLayout::Entry& e) { return !keep || keep(e); }

}  // namespace

void WriteOutputs(const OutputLayout& layout, const std::vector<double>& values,
                  nlohmann::json& out, const EntryFilter& keep, std::string_view suffix) {
  for (const OutputLayout::Entry& e : layout.entries()) {
    if (!Accepts(keep, e)) continue;
    const OutputDeclaration& d = e.declaration();
    const double v = values[static_cast<size_t>(e.offset)];
    nlohmann::json& node = NodeAt(out, WithSuffix(e.pointer, suffix));
    switch (d.kind) {
      case OutputKind::kNumber: node = v; break;
      case OutputKind::kCount: node = static_cast<long long>(v); break;
      case OutputKind::kLabel: node = std::string(d.labels[static_cast<size_t>(v)]); break;
      case OutputKind::kMatrix: {
        node = nlohmann::json::array();
        for (int r = 0; r < d.rows; ++r) {
          nlohmann::json row = nlohmann::json::array();
          for (int c = 0; c < d.columns; ++c) {
            row.push_back(values[static_cast<size_t>(e.offset + r * d.columns + c)]);
          }
          node.push_back(std::move(row));
        }
        break;
      }
    }
  }
}

nlohmann::json UnitsOf(const OutputLayout& layout, const EntryFilter& keep, std::string_view suffix) {
  nlohmann::json units = nlohmann::json::object();
  for (const OutputLayout::Entry& e : layout.entries()) {
    const OutputDeclaration& d = e.declaration();
    if (!Accepts(keep, e) || d.kind == OutputKind::kLabel) continue;
    units[WithSuffix(e.pointer, suffix)] = std::string(d.unit);
  }
  return units;
}

nlohmann::json GradientToJson(const DesignEvaluation& ev) {
  nlohmann::json out = nlohmann::json::object();
  std::vector<std::string> parameters;
  for (const DesignParameter& p : ev.parameters) parameters.push_back(PointerOf(p));
  const std::vector<int>& rows = ev.layout->differentiable();
  for (size_t r = 0; r < rows.size(); ++r) {
    // The rows EvaluateDesign's gradient_outputs left out are NaN throughout.
    if (!parameters.empty() && ev.gradient.row(static_cast<Eigen::Index>(r)).array().isNaN().all()) continue;
    nlohmann::json& row = out[ev.layout->entries()[static_cast<size_t>(rows[r])].pointer] =
        nlohmann::json::object();
    for (size_t j = 0; j < parameters.size(); ++j) {
      row[parameters[j]] = ev.gradient(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(j));
    }
  }
  return out;
}

nlohmann::json EvaluationToJson(const DesignEvaluation& ev, const nlohmann::json& spec) {
  nlohmann::json out = nlohmann::json::object();
  WriteOutputs(*ev.layout, ev.values, out);
  if (!ev.parameters.empty()) out["gradient"] = GradientToJson(ev);
  out["units"] = UnitsOf(*ev.layout);
  if (!spec.is_null()) out["spec"] = spec;
  out["version"] = kVersion;
  return out;
}

std::string MetricLabel(const std::string& pointer) {
  const std::optional<OutputMatch> match = MatchOutput(std::string(ScenarioOutput(pointer)));
  if (!match) return pointer;
  std::string quantity = OutputLabel(*match->declaration, match->instance);
  // A scenario's metric, or an aggregate over them: "driver ISO 2631-1 total value, max over
  // scenarios", "..., laden_15".
  if (const std::string_view scenario = ScenarioOf(pointer); !scenario.empty()) {
    const bool aggregate = scenario == "max" || scenario == "mean" || scenario == "weighted";
    quantity += ", " + std::string(scenario) + (aggregate ? " over scenarios" : "");
  }
  if (match->declaration->unit.empty()) return quantity;
  return quantity + " [" + std::string(match->declaration->unit) + "]";
}

std::string MetricLabel(const std::string& pointer, double scale) {
  const std::string label = MetricLabel(pointer);
  if (scale == 1.0) return label;
  const size_t open = label.rfind(" [");
  if (label == pointer || open == std::string::npos || label.back() != ']') {
    return FormatNumber(scale) + " x " + pointer;
  }
  const std::string quantity = label.substr(0, open);
  const std::string unit = label.substr(open + 2, label.size() - open - 3);
  // A prefix goes on the unit's first symbol when that is m, N or rad with no exponent of its
  // own: mm/s² is 1e-3 m/s², but mm² would be 1e-6 m².
  const size_t symbol_end = std::min(unit.find(' '), unit.find('/'));
  const std::string first = unit.substr(0, symbol_end);
  const bool prefixable = first == "m" || first == "N" || first == "rad";
  constexpr std::pair<double, const char*> kPrefixes[] = {
      {1e3, "m"}, {1e6, "µ"}, {1e9, "n"}, {1e-3, "k"}};
  if (prefixable) {
    for (const auto& [factor, prefix] : kPrefixes) {
      if (scale == factor) return quantity + " [" + prefix + unit + "]";
    }
  }
  // Otherwise the factor: in the unit where it reads as a plain number ("[0.01 m]"), else on
  // the value ("... [m] x 3" for a scale of 3).
  const std::string reciprocal = FormatNumber(1.0 / scale);
  if (reciprocal.size() <= 6 && std::stod(reciprocal) * scale == 1.0) {
    return quantity + " [" + reciprocal + " " + unit + "]";
  }
  return quantity + " [" + unit + "] x " + FormatNumber(scale);
}

namespace {

// The quantity a design field is ("front damping", "ISO 8608 road class"), or "".
std::string VariableQuantity(const std::string& scenario_path) {
  // A per_scenario variable's column: the field's quantity in that scenario.
  if (const std::string_view scenario = ScenarioOf(scenario_path); !scenario.empty()) {
    const std::string quantity = VariableQuantity(std::string(ScenarioOutput(scenario_path)));
    return quantity.empty() ? quantity : quantity + ", " + std::string(scenario);
  }
  const std::string& path = scenario_path;
  if (const std::optional<DesignParameter> p = DesignParameterAt(path)) return Describe(*p);
  if (const DesignChoiceField* choice = DesignChoiceAt(path)) {
    return choice->choice == DesignChoice::kRoadClass ? "ISO 8608 road class" : "control law";
  }
  if (path == "/monte_carlo/actuator") return "actuator";
  for (const char* axle : {"front", "rear"}) {
    if (path == std::string("/vehicle/") + axle + "/rattle_space") return std::string(axle) + " rattle space";
  }
  if (path == "/health/exposure_hours") return "daily exposure time";
  return "";
}

}  // namespace

std::string VariableUnit(const std::string& scenario_path) {
  const std::string path(ScenarioOutput(scenario_path));
  if (const std::optional<DesignParameter> p = DesignParameterAt(path)) return UnitOf(p->field);
  if (path == "/vehicle/front/rattle_space" || path == "/vehicle/rear/rattle_space") return "m";
  if (path == "/health/exposure_hours") return "h";
  return "";
}

std::string MetricUnit(const std::string& pointer) {
  const std::optional<OutputMatch> match = MatchOutput(std::string(ScenarioOutput(pointer)));
  return match ? std::string(match->declaration->unit) : "";
}

std::string VariableLabel(const std::string& path) {
  const std::string quantity = VariableQuantity(path);
  if (quantity.empty()) return path;
  const std::string unit = VariableUnit(path);
  return unit.empty() ? quantity : quantity + " [" + unit + "]";
}

std::string VariableValueLabel(const std::string& path, double value) {
  const std::string quantity = VariableQuantity(path);
  std::string text;
  if (path == "/monte_carlo/actuator") {
    text = value == 0 ? "active" : "semi_active_clipped";
  } else {
    text = DesignValueText(path, value);
  }
  if (quantity.empty()) return path + " = " + text;
  const std::string unit = VariableUnit(path);
  return quantity + " = " + text + (unit.empty() || unit == "-" ? "" : " " + unit);
}

bool IsDifferentiableOutput(const std::string& pointer) {
  const std::optional<OutputMatch> match = MatchOutput(pointer);
  return match && match->declaration->differentiable;
}

}  // namespace halfcar
