// A study's designs read field by field against the same designs read from their documents
// (ParseDesignSpec of the base with the values written in): the same Design, or the same
// error, for values inside and outside every field's range and across the rules between
// fields.
#include "study/study_designs.h"

#include <random>

#include <gtest/gtest.h>

#include "base/errors.h"
#include "spec/design_pointer.h"
#include "study/study_tasks.h"
#include "support/seed_vehicle.h"

namespace halfcar {
namespace {

// The design, or the error, ParseDesignSpec gives for the document at these values.
struct Read {
  std::optional<DesignSpec> spec;
  std::string error;
};
Read FromDocument(const StudyDesigns& designs, const std::vector<double>& fixed,
                  const std::vector<double>& values) {
  try {
    return {ParseDesignSpec(designs.Document(fixed, values), designs.base_dir()), ""};
  } catch (const InputError& e) {
    return {std::nullopt, e.what()};
  }
}
Read Direct(const StudyDesigns& designs, const std::vector<double>& fixed,
            const std::vector<double>& values) {
  try {
    return {designs.Read(fixed, values), ""};
  } catch (const InputError& e) {
    return {std::nullopt, e.what()};
  }
}

void ExpectSame(const Read& a, const Read& b, const std::string& what) {
  SCOPED_TRACE(what);
  ASSERT_EQ(a.spec.has_value(), b.spec.has_value()) << a.error << " | " << b.error;
  if (!a.spec) {
    EXPECT_EQ(a.error, b.error);
    return;
  }
  const Design& x = a.spec->design;
  const Design& y = b.spec->design;
  for (const DesignParameter& p : AllDesignParameters()) {
    const double u = ValueOf(x, p), v = ValueOf(y, p);
    EXPECT_TRUE(u == v || (std::isnan(u) && std::isnan(v))) << PointerOf(p);
  }
  EXPECT_EQ(x.vehicle.points.size(), y.vehicle.points.size());
  EXPECT_EQ(x.vehicle.front.rattle_space, y.vehicle.front.rattle_space);
  EXPECT_EQ(x.control.law, y.control.law);
  EXPECT_EQ(x.road.iso8608_class, y.road.iso8608_class);
  EXPECT_EQ(x.health.exposure_hours, y.health.exposure_hours);
  EXPECT_EQ(a.spec->linearization.tolerance, b.spec->linearization.tolerance);
}

TEST(StudyDesigns, EveryFieldReadsAsItsDocumentDoes) {
  nlohmann::json base = testing::SeedSpec();
  base["vehicle"]["points"] = {{{"name", "driver"}, {"x", 0.3}}};
  std::mt19937_64 random(3);
  for (const DesignParameter& p : AllDesignParameters()) {
    const StudyDesigns designs(base, testing::SourceDir(), {}, {PointerOf(p)});
    const NumberRule range = RangeOf(p.field);
    const double lo = std::isfinite(range.lower) ? range.lower : -1e6;
    const double hi = std::isfinite(range.upper) ? range.upper : 1e6;
    std::vector<double> values = {lo, hi, 0.0, -1.0, 1e300, -1e300, std::nextafter(lo, -1e308),
                                  std::nextafter(hi, 1e308)};
    std::uniform_real_distribution<double> inside(lo, hi);
    for (int k = 0; k < 6; ++k) values.push_back(inside(random));
    for (double v : values) {
      ExpectSame(FromDocument(designs, {}, {v}), Direct(designs, {}, {v}),
                 PointerOf(p) + " = " + std::to_string(v));
    }
  }
}

TEST(StudyDesigns, RulesBetweenFieldsReadAsTheirDocumentsDo) {
  nlohmann::json base = testing::SeedSpec();
  base["vehicle"]["points"] = {{{"name", "driver"}, {"x", 2.0}}};
  // beta + gamma >= 0 across two variables; a point beyond the body when the axles move in.
  const StudyDesigns law(base, "", {}, {"/vehicle/front/bouc_wen/beta", "/vehicle/front/bouc_wen/gamma"});
  ExpectSame(FromDocument(law, {}, {0.5, -0.6}), Direct(law, {}, {0.5, -0.6}), "beta + gamma < 0");
  ExpectSame(FromDocument(law, {}, {0.5, -0.4}), Direct(law, {}, {0.5, -0.4}), "beta + gamma > 0");
  const StudyDesigns axles(base, "", {"/vehicle/front/cg_distance"}, {"/vehicle/rear/cg_distance"});
  ExpectSame(FromDocument(axles, {0.3}, {0.3}), Direct(axles, {0.3}, {0.3}), "point beyond the body");
  ExpectSame(FromDocument(axles, {1.0}, {1.3}), Direct(axles, {1.0}, {1.3}), "point on the body");
  EXPECT_FALSE(Direct(axles, {0.3}, {0.3}).spec);
  // A roughness variable beside the base's road class: the reader's error.
  nlohmann::json classed = testing::SeedSpec();
  classed["road"] = {{"iso8608_class", "C"}, {"speed", 20}};
  const StudyDesigns road(classed, "", {}, {"/road/roughness"});
  const Read r = Direct(road, {}, {1e-5});
  ASSERT_FALSE(r.spec);
  EXPECT_EQ(r.error, FromDocument(road, {}, {1e-5}).error);
  // A path that names no continuous field is read from the document every time.
  const StudyDesigns tolerance(testing::SeedSpec(), "", {}, {"/linearization/tolerance"});
  ExpectSame(FromDocument(tolerance, {}, {1e-8}), Direct(tolerance, {}, {1e-8}), "tolerance");
}

// The fields of strings (a road class, a law; values are indices) read field by field as
// their documents do: the class replaces the base's roughness, a law beside a continuous
// field, preview_lqr on a base without weights is the reader's error, and an index that names
// no choice is refused.
TEST(StudyDesigns, ChoiceFieldsReadAsTheirDocumentsDo) {
  const nlohmann::json base = testing::SeedSpec();  // road by roughness, preview_lqr with weights
  const StudyDesigns road(base, "", {}, {"/road/iso8608_class", "/road/speed"});
  for (double k = 0; k < 8; ++k) {
    ExpectSame(FromDocument(road, {}, {k, 15.0}), Direct(road, {}, {k, 15.0}), "class " + std::to_string(k));
    EXPECT_EQ(Direct(road, {}, {k, 15.0}).spec->design.road.iso8608_class, std::string(1, char('A' + int(k))));
  }
  EXPECT_FALSE(road.Document({}, {2.0, 15.0})["road"].contains("roughness"));
  EXPECT_EQ(road.Document({}, {2.0, 15.0})["road"]["iso8608_class"], "C");
  const StudyDesigns law(base, "", {"/control/preview_distance"}, {"/control/law"});
  for (double k : {0.0, 1.0}) {
    ExpectSame(FromDocument(law, {1.5}, {k}), Direct(law, {1.5}, {k}), "law " + std::to_string(k));
  }
  EXPECT_EQ(Direct(law, {1.5}, {0.0}).spec->design.control.law, ControlLaw::kPassive);
  nlohmann::json passive = base;
  passive["control"] = {{"law", "passive"}};
  const StudyDesigns unweighted(passive, "", {}, {"/control/law"});
  ExpectSame(FromDocument(unweighted, {}, {1.0}), Direct(unweighted, {}, {1.0}), "preview_lqr without weights");
  EXPECT_FALSE(Direct(unweighted, {}, {1.0}).spec);
  EXPECT_THROW(road.Document({}, {8.0, 15.0}), std::invalid_argument);
  EXPECT_THROW(road.Document({}, {0.5, 15.0}), std::invalid_argument);
}

TEST(StudyTasks, RecordsReadBackAndBadBytesAreRefused) {
  const DesignValues d{{20.0},
                       {1.5, -0.0, 3e-300},
                       {{DesignField::kDamping, 1}, {DesignField::kSpeed, 0}},
                       {"/comfort/driver/total_value", ""}};
  const std::optional<DesignValues> back = DecodeDesignValues(EncodeDesignValues(d));
  ASSERT_TRUE(back);
  EXPECT_EQ(back->fixed, d.fixed);
  EXPECT_EQ(back->values, d.values);
  EXPECT_TRUE(std::signbit(back->values[1]));
  EXPECT_EQ(back->gradient, d.gradient);
  EXPECT_EQ(back->gradient_outputs, d.gradient_outputs);
  const std::string design_bytes = EncodeDesignValues(d);
  EXPECT_FALSE(DecodeDesignValues(design_bytes.substr(0, design_bytes.size() - 1)));
  EXPECT_FALSE(DecodeDesignValues(design_bytes + "x"));
  EvaluationValues e;
  e.layout = 0x1234567890abcdefULL;
  e.values = {1.0, 2.0, NAN};
  e.gradient = Eigen::MatrixXd::Random(2, 3);
  const std::optional<EvaluationValues> eb = DecodeEvaluationValues(EncodeEvaluationValues(e));
  ASSERT_TRUE(eb);
  EXPECT_EQ(eb->layout, e.layout);
  EXPECT_EQ(eb->values[1], 2.0);
  EXPECT_TRUE(std::isnan(eb->values[2]));
  EXPECT_EQ(eb->gradient, e.gradient);
  // Truncated, extended or foreign bytes are no record.
  const std::string bytes = EncodeEvaluationValues(e);
  EXPECT_FALSE(DecodeEvaluationValues(bytes.substr(0, bytes.size() - 1)));
  EXPECT_FALSE(DecodeEvaluationValues(bytes + "x"));
  EXPECT_FALSE(DecodeEvaluationValues("{\"rms\": 1}"));
  EXPECT_FALSE(DecodeDesignValues(EncodeEvaluationValues(e)));
  EXPECT_FALSE(DecodeDesignValues(""));
  // A task of bad bytes is a failed outcome, not a crash.
  const auto designs = std::make_shared<const StudyDesigns>(testing::SeedSpec(), "",
                                                            std::vector<std::string>{},
                                                            std::vector<std::string>{"/road/speed"});
  const TaskFunction f = MakeStudyTaskFunction(designs, MonteCarloOptions{});
  const TaskOutcome bad = f({study_task::kEvaluate, 1, "garbage", {}}, 1);
  EXPECT_EQ(bad.failure, TaskFailure::kOther);
  EXPECT_NE(bad.reason.find("evaluation error"), std::string::npos);
  const TaskOutcome invalid = f({study_task::kEvaluate, 1, EncodeDesignValues({{}, {-3.0}, {}, {}}), {}}, 1);
  EXPECT_EQ(invalid.failure, TaskFailure::kInput);
  EXPECT_EQ(invalid.reason.rfind("invalid design: /road/speed: -3.0 is not allowed", 0), 0u) << invalid.reason;
}

}  // namespace
}  // namespace halfcar
