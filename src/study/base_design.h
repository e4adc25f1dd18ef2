#pragma once
// The base design of a study, the one its report compares the chosen designs with: the
// study's design with the variables at the values where the study starts (a sweep's first
// point; an optimization's initial values, which are the design's own unless the study gives
// others), at each for_each value. Evaluated here, outside the evaluation store and the
// study's rows and counts.
#include <nlohmann/json.hpp>

#include "spec/study_spec.h"
#include "study/design_evaluator.h"
#include "study/study_problem.h"

namespace halfcar {

// summary.json's "base": {"description": ..., "designs": [{"fixed": {path: value} (for_each
// only), "values": {path: value}, "ok": bool, "reason": text (failed only), "metrics":
// {metric: value} (every metric of evaluations.csv; null where not a finite number)}]}.
nlohmann::json BaseDesignSummary(const StudySpec& spec, const StudyProblem& problem,
                                 const DesignEvaluator& evaluator);

}  // namespace halfcar
