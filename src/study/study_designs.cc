#include "study/study_designs.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "model/iso8608_road_class.h"
#include "spec/design_pointer.h"
#include "spec/json_pointer.h"

namespace halfcar {

namespace {

bool IsBoucWenSum(DesignField f) { return f == DesignField::kBoucWenBeta || f == DesignField::kBoucWenGamma; }

// The rules ReadDesignSpec states between fields, for the fields a study can set: beta +
// gamma >= 0 of each law, and every body point within a wheelbase beyond either axle.
bool KeepsRules(const Design& d, bool laws, bool points) {
  if (laws) {
    for (const AxleParameters* a : {&d.vehicle.front, &d.vehicle.rear}) {
      if (a->bouc_wen.beta + a->bouc_wen.gamma < 0) return false;
    }
  }
  if (points) {
    const double a = d.vehicle.front.cg_distance, b = d.vehicle.rear.cg_distance, L = a + b;
    for (const BodyPoint& p : d.vehicle.points) {
      if (!NumberRule::Closed(-(b + L), a + L).Admits(p.x)) return false;
    }
  }
  return true;
}

}  // namespace

StudyDesigns::StudyDesigns(nlohmann::json base, std::string base_dir,
                           std::vector<std::string> fixed_paths,
                           std::vector<std::string> variable_paths)
    : base_(std::move(base)), base_dir_(std::move(base_dir)),
      fixed_paths_(std::move(fixed_paths)), variable_paths_(std::move(variable_paths)) {
  columns_ = variable_paths_;
  context_ = CanonicalDesignText(base_);
  for (const auto* paths : {&fixed_paths_, &variable_paths_}) {
    context_ += "\n";
    for (const std::string& p : *paths) context_ += p + "\n";
  }
  // Field by field only where every path names a continuous field or a choice and the base
  // reads as it is (a base whose variables fill missing fields is read from each document).
  bool has_class = base_.contains("road") && base_["road"].is_object() &&
                   base_["road"].contains("iso8608_class");
  bool varies_roughness = false;
  for (const auto* paths : {&fixed_paths_, &variable_paths_}) {
    for (const std::string& path : *paths) {
      const std::optional<DesignParameter> p = DesignParameterAt(path);
      const DesignChoiceField* choice = DesignChoiceAt(path);
      if (choice && choice->choice == DesignChoice::kRoadClass) has_class = true;
      varies_roughness = varies_roughness || (p && p->field == DesignField::kRoughness);
      // A roughness beside a class is an error the reader states.
      if ((!p && !choice) || (has_class && varies_roughness)) {
        fields_.clear();
        choices_.clear();
        return;
      }
      if (p) fields_.push_back({*p, fields_.size() + choices_.size()});
      if (choice) choices_.push_back({choice, fields_.size() + choices_.size()});
    }
  }
  // A controller's weights are read only when the base has them: a preview_lqr design of a
  // base without them is the reader's error.
  base_has_weights_ = base_.contains("control") && base_["control"].is_object() &&
                      base_["control"].contains("weights");
  try {
    read_base_ = ParseDesignSpec(base_, base_dir_);
  } catch (const InputError&) {
    fields_.clear();
    choices_.clear();
  }
}

StudyDesigns::StudyDesigns(nlohmann::json base, std::string base_dir,
                           std::vector<std::string> fixed_paths,
                           std::vector<std::string> variable_paths,
                           std::vector<DesignScenario> scenarios,
                           std::vector<VariableSchedule> schedules)
    : StudyDesigns(std::move(base), std::move(base_dir), std::move(fixed_paths),
                   std::move(variable_paths)) {
  scenarios_ = std::move(scenarios);
  if (scenarios_.empty()) return;
  for (const DesignScenario& s : scenarios_) {
    scenario_designs_.emplace_back(s.design, base_dir_, fixed_paths_, variable_paths_);
  }
  schedules.resize(variable_paths_.size());
  // The shared variables first, then scenario after scenario the blocks it opens
  // (ToOptimizationVariables' order).
  const size_t count = scenarios_.size();
  columns_.clear();
  column_of_.assign(variable_paths_.size(), std::vector<size_t>(count));
  for (size_t j = 0; j < variable_paths_.size(); ++j) {
    if (!schedules[j].block_of.empty()) continue;
    column_of_[j].assign(count, columns_.size());
    columns_.push_back(variable_paths_[j]);
  }
  std::vector<std::vector<size_t>> block_column(variable_paths_.size());
  for (size_t k = 0; k < count; ++k) {
    for (size_t j = 0; j < variable_paths_.size(); ++j) {
      const VariableSchedule& schedule = schedules[j];
      if (schedule.block_of.empty()) continue;
      const auto b = static_cast<size_t>(schedule.block_of.at(k));
      block_column[j].resize(schedule.blocks.size(), SIZE_MAX);
      if (block_column[j][b] == SIZE_MAX) {
        block_column[j][b] = columns_.size();
        columns_.push_back(ScenarioMetric(schedule.blocks[b], variable_paths_[j]));
      }
      column_of_[j][k] = block_column[j][b];
    }
  }
}

StudyDesigns StudyDesigns::Of(const StudySpec& spec) {
  std::vector<std::string> fixed, variables;
  if (spec.for_each) fixed.push_back(spec.for_each->path);
  std::vector<VariableSchedule> schedules;
  for (size_t j = 0; j < spec.variables.size(); ++j) {
    variables.push_back(spec.variables[j].path);
    schedules.push_back(ScheduleOf(spec, j));
  }
  std::vector<DesignScenario> scenarios;
  for (const StudyScenario& s : spec.scenarios) scenarios.push_back({s.name, s.weight, s.design});
  return StudyDesigns(spec.design, spec.base_dir, std::move(fixed), std::move(variables),
                      std::move(scenarios), std::move(schedules));
}

size_t StudyDesigns::ColumnOf(size_t variable, int s) const {
  if (scenarios_.empty()) return variable;
  return column_of_.at(variable).at(static_cast<size_t>(std::max(s, 0)));
}

std::vector<double> StudyDesigns::AggregateShares(ScenarioAggregate over) const {
  std::vector<double> shares(scenarios_.size(), 1.0 / static_cast<double>(std::max<size_t>(scenarios_.size(), 1)));
  if (over != ScenarioAggregate::kWeighted) return shares;
  double total = 0;
  for (const DesignScenario& s : scenarios_) total += s.weight;
  for (size_t k = 0; k < scenarios_.size(); ++k) shares[k] = scenarios_[k].weight / total;
  return shares;
}

std::vector<double> StudyDesigns::ScenarioValues(const std::vector<double>& point, int s) const {
  if (scenarios_.empty()) return point;
  std::vector<double> values(variable_paths_.size());
  for (size_t j = 0; j < values.size(); ++j) values[j] = point.at(ColumnOf(j, s));
  return values;
}

nlohmann::json StudyDesigns::Document(const std::vector<double>& fixed,
                                      const std::vector<double>& values) const {
  return ApplyDesignValues(ApplyDesignValues(base_, fixed_paths_, fixed), variable_paths_, values);
}

DesignSpec StudyDesigns::Read(const std::vector<double>& fixed,
                              const std::vector<double>& values) const {
  const size_t paths = fixed_paths_.size() + variable_paths_.size();
  if (read_base_ && fields_.size() + choices_.size() == paths && fixed.size() == fixed_paths_.size() &&
      values.size() == variable_paths_.size()) {
    const auto value = [&](size_t i) { return i < fixed.size() ? fixed[i] : values[i - fixed.size()]; };
    DesignSpec d = *read_base_;
    bool in_range = true, laws = false, points = false;
    for (size_t k = 0; k < fields_.size() && in_range; ++k) {
      const double v = value(fields_[k].position);
      const DesignField field = fields_[k].parameter.field;
      in_range = RangeOf(field).Admits(v);
      laws = laws || IsBoucWenSum(field);
      points = points || field == DesignField::kCgDistance;
      ValueOf(d.design, fields_[k].parameter) = v;
    }
    for (size_t k = 0; k < choices_.size() && in_range; ++k) {
      const double v = value(choices_[k].position);
      const DesignChoiceField& field = *choices_[k].field;
      in_range = v >= 0 && v < static_cast<double>(field.choices.size()) && v == std::floor(v);
      if (!in_range) break;
      const std::string& text = field.choices[static_cast<size_t>(v)];
      if (field.choice == DesignChoice::kRoadClass) {
        d.design.road.iso8608_class = text;
        d.design.road.roughness = *Iso8608Roughness(text);
      } else {
        d.design.control.law = text == "passive" ? ControlLaw::kPassive : ControlLaw::kPreviewLqr;
        in_range = d.design.control.law == ControlLaw::kPassive || base_has_weights_;
      }
    }
    if (in_range && KeepsRules(d.design, laws, points)) return d;
  }
  return ParseDesignSpec(Document(fixed, values), base_dir_);
}

}  // namespace halfcar
