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

class StudyDesigns {
 public:
  StudyDesigns(nlohmann::json base, std::string base_dir, std::vector<std::string> fixed_paths,
               std::vector<std::string> variable_paths);
  // The designs of `spec`: its design, the for_each path (if any), the variables' paths.
  static StudyDesigns Of(const StudySpec& spec);

  const std::vector<std::string>& fixed_paths() const { return fixed_paths_; }
  const std::vector<std::string>& variable_paths() const { return variable_paths_; }
  const std::string& base_dir() const { return base_dir_; }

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
};

}  // namespace halfcar
