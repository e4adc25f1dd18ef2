#pragma once
// The designs of a study: its base design document with values at the fixed (for_each) paths
// and at the variables' paths (a choice field's value is its index, design_pointer.h
// ApplyDesignValues). A design is named by those values; as a document (what a
// person reads: best_design.json) it is the base with the values written in, and for an
// evaluation it is read once, as the base's Design with the fields the paths name set
// directly. Every rank of an MPI job builds the same StudyDesigns from the study, so a task
// carries the values alone.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "model/design_parameter.h"
#include "spec/design_pointer.h"
#include "spec/design_spec.h"
#include "spec/study_spec.h"

namespace halfcar {

// A multi-scenario study's scenarios (study.scenarios) as its designs see them.
struct DesignScenario {
  std::string name;
  double weight = 1;
  nlohmann::json design;  // the study's design with the scenario's patch applied
};

class StudyDesigns {
 public:
  StudyDesigns(nlohmann::json base, std::string base_dir, std::vector<std::string> fixed_paths,
               std::vector<std::string> variable_paths);
  // The same designs in each of `scenarios`, each variable path on its schedule (one per
  // path; an empty one: shared by all scenarios).
  StudyDesigns(nlohmann::json base, std::string base_dir, std::vector<std::string> fixed_paths,
               std::vector<std::string> variable_paths, std::vector<DesignScenario> scenarios,
               std::vector<VariableSchedule> schedules);
  // The designs of `spec`: its design, the for_each path (if any), the variables' paths, its
  // scenarios.
  static StudyDesigns Of(const StudySpec& spec);

  const std::vector<std::string>& fixed_paths() const { return fixed_paths_; }
  // The design fields the variables set, one per variable.
  const std::vector<std::string>& variable_paths() const { return variable_paths_; }
  const std::string& base_dir() const { return base_dir_; }

  // Scenarios (none: a point's values are the variables' values, one per path). With
  // scenarios a point (what the optimizers vary) holds the shared variables' values, then
  // each scenario's values of the per_scenario ones; `columns` names them: the path, or
  // /scenarios/<name><path>.
  int scenario_count() const { return static_cast<int>(scenarios_.size()); }
  const DesignScenario& scenario(int s) const { return scenarios_[static_cast<size_t>(s)]; }
  // The designs of scenario s: its patched design with the same paths.
  const StudyDesigns& InScenario(int s) const { return scenario_designs_[static_cast<size_t>(s)]; }
  const std::vector<std::string>& columns() const { return columns_; }
  // The variables' values (one per path) of a point in scenario s; s = -1: the shared design's
  // (per_scenario variables at the first scenario's values).
  std::vector<double> ScenarioValues(const std::vector<double>& point, int s) const;
  // The point's column of variable `variable` in scenario s (the same for every s if shared).
  size_t ColumnOf(size_t variable, int s) const;
  // Each scenario's share in a mean (1/S) or weighted (w_s / sum w) aggregate: the aggregate
  // is sum_s share_s f_s, and its derivative the same sum of theirs.
  std::vector<double> AggregateShares(ScenarioAggregate over) const;

  // The design document at these values.
  nlohmann::json Document(const std::vector<double>& fixed, const std::vector<double>& values) const;
  // The design at these values, as ParseDesignSpec reads Document(fixed, values): set field by
  // field where every path names a continuous field whose value is in its range, or a choice,
  // and the result keeps the rules between fields; read from the document otherwise (whose
  // InputError names the path).
  DesignSpec Read(const std::vector<double>& fixed, const std::vector<double>& values) const;
  // What identifies the study's designs besides their values: the canonical text of the base
  // document and the paths.
  const std::string& context() const { return context_; }

 private:
  nlohmann::json base_;
  std::string base_dir_;
  std::vector<std::string> fixed_paths_, variable_paths_;
  std::string context_;
  // The base as read, and the fields of all paths with their positions among the values
  // (fixed first): set only when the base reads, every path names a continuous field or a
  // choice and no path is a roughness beside a road class.
  std::optional<DesignSpec> read_base_;
  struct Field {
    DesignParameter parameter;
    size_t position;
  };
  struct Choice {
    const DesignChoiceField* field;
    size_t position;
  };
  std::vector<Field> fields_;
  std::vector<Choice> choices_;
  bool base_has_weights_ = false;
  std::vector<DesignScenario> scenarios_;
  std::vector<StudyDesigns> scenario_designs_;
  // column_of_[j][s]: the point's column of variable j in scenario s.
  std::vector<std::vector<size_t>> column_of_;
  std::vector<std::string> columns_;
};

}  // namespace halfcar
