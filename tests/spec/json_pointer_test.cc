#include "spec/json_pointer.h"

#include <gtest/gtest.h>

namespace halfcar {
namespace {

const nlohmann::json kDesign = nlohmann::json::parse(R"({
  "vehicle": {"front": {"damping": 1290, "bouc_wen": {"A": 1.5}}},
  "control": {"law": "preview_lqr", "weights": {"front": {"control_force": 5e-9}}}
})");

TEST(CheckVariablePointer, AcceptsNumbersAndAbsentKeysOfExistingObjects) {
  EXPECT_EQ(CheckVariablePointer(kDesign, "/vehicle/front/damping"), "");
  EXPECT_EQ(CheckVariablePointer(kDesign, "/vehicle/front/bouc_wen/A"), "");
  EXPECT_EQ(CheckVariablePointer(kDesign, "/control/preview_distance"), "");  // optional field
}

TEST(CheckVariablePointer, RejectsWhatIsNotANumericField) {
  EXPECT_NE(CheckVariablePointer(kDesign, "control/law"), "");          // no leading slash
  EXPECT_NE(CheckVariablePointer(kDesign, "/control/law"), "");         // a string
  EXPECT_NE(CheckVariablePointer(kDesign, "/vehicle/front"), "");       // an object
  EXPECT_NE(CheckVariablePointer(kDesign, "/vehicle/middle/damping"), "");  // no parent
  EXPECT_NE(CheckVariablePointer(kDesign, "/vehicle/front~2"), "");     // bad escape
  EXPECT_NE(CheckVariablePointer(kDesign, "/vehicle/front/damping/x"), "");
  EXPECT_NE(CheckVariablePointer(kDesign, "/control/law").find("string"), std::string::npos);
}

TEST(CheckVariablePointer, AnAbsentOptionalObjectIsCreatedWhereItsParentExists) {
  const std::vector<std::string> optional = {"/control/weights/body", "/health"};
  EXPECT_EQ(CheckVariablePointer(kDesign, "/control/weights/body/heave_acceleration", optional), "");
  EXPECT_EQ(CheckVariablePointer(kDesign, "/health/exposure_hours", optional), "");
  // Not without the list, not for another absent object, not two levels down.
  EXPECT_NE(CheckVariablePointer(kDesign, "/control/weights/body/heave_acceleration"), "");
  EXPECT_NE(CheckVariablePointer(kDesign, "/control/weights/bodyy/heave_acceleration", optional), "");
  nlohmann::json passive = kDesign;
  passive["control"].erase("weights");
  EXPECT_NE(CheckVariablePointer(passive, "/control/weights/body/heave_acceleration", optional), "");
  const nlohmann::json d = ApplyVariables(kDesign, {"/control/weights/body/heave_acceleration"}, {0.5});
  EXPECT_EQ(d["control"]["weights"]["body"], nlohmann::json::parse(R"({"heave_acceleration": 0.5})"));
}

TEST(ApplyVariables, SetsExactlyTheNamedFields) {
  const nlohmann::json d = ApplyVariables(kDesign, {"/vehicle/front/damping", "/control/preview_distance"},
                                          {1500.5, 2.0});
  EXPECT_EQ(d["vehicle"]["front"]["damping"].get<double>(), 1500.5);
  EXPECT_EQ(d["control"]["preview_distance"].get<double>(), 2.0);
  nlohmann::json expected = kDesign;
  expected["vehicle"]["front"]["damping"] = 1500.5;
  expected["control"]["preview_distance"] = 2.0;
  EXPECT_EQ(d, expected);
  EXPECT_EQ(kDesign["vehicle"]["front"]["damping"].get<int>(), 1290);  // input untouched
  EXPECT_THROW(ApplyVariables(kDesign, {"/a"}, {}), std::invalid_argument);
}

TEST(ReadMetric, ResolvesNumbersOnly) {
  const auto out = nlohmann::json::parse(R"({"rms": {"front": {"tyre_deflection": 0.004}},
                                             "version": "0.1", "a~b": {"c/d": 3}})");
  EXPECT_DOUBLE_EQ(*ReadMetric(out, "/rms/front/tyre_deflection"), 0.004);
  EXPECT_DOUBLE_EQ(*ReadMetric(out, "/a~0b/c~1d"), 3.0);  // RFC 6901 escapes
  EXPECT_FALSE(ReadMetric(out, "/rms/front"));
  EXPECT_FALSE(ReadMetric(out, "/version"));
  EXPECT_FALSE(ReadMetric(out, "/rms/rear/tyre_deflection"));
  EXPECT_FALSE(ReadMetric(out, "rms"));
  EXPECT_FALSE(ReadMetric(out, ""));
}

TEST(NumericLeaves, ListsEveryNumberOutsideSkippedTrees) {
  const auto out = nlohmann::json::parse(
      R"({"b": {"y": 1, "x": 2.5, "s": "t"}, "a": 3, "arr": [1, 2], "spec": {"z": 1}})");
  const std::vector<std::string> expected = {"/a", "/b/x", "/b/y"};
  EXPECT_EQ(NumericLeaves(out, {"/spec"}), expected);
  for (const auto& p : NumericLeaves(out, {"/spec"})) EXPECT_TRUE(ReadMetric(out, p)) << p;
}

TEST(CanonicalDesignText, SameDesignSameTextWhateverTheSpelling) {
  const auto a = nlohmann::json::parse(R"({"x": 1290, "y": {"b": 0.1, "a": 2}})");
  const auto b = nlohmann::json::parse(R"({"y": {"a": 2.0, "b": 1e-1}, "x": 1290.0})");
  EXPECT_EQ(CanonicalDesignText(a), CanonicalDesignText(b));
  const auto c = nlohmann::json::parse(R"({"y": {"a": 2.0, "b": 0.1000000000000001}, "x": 1290})");
  EXPECT_NE(CanonicalDesignText(a), CanonicalDesignText(c));
  // Round trip: the text reads back to the same numbers bit for bit.
  const double v = 0.1 + 0.2;
  const auto d = nlohmann::json::parse(CanonicalDesignText(nlohmann::json{{"v", v}}));
  EXPECT_EQ(d["v"].get<double>(), v);
}

}  // namespace
}  // namespace halfcar
