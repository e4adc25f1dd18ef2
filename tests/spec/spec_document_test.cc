#include "spec/spec_document.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "base/errors.h"
#include "spec/design_spec.h"
#include "spec/json_reader.h"
#include "support/seed_vehicle.h"

namespace halfcar {
namespace {

// A study's `base` is merged as the study reader merges it, and dropped.
TEST(ResolveFileReferences, MergesTheBaseSpecAndDropsIt) {
  const nlohmann::json study = ReadJsonFile(testing::StudiesDir() + "/comfort_vs_road_holding.json");
  const nlohmann::json resolved = ResolveFileReferences(study, testing::StudiesDir());
  EXPECT_FALSE(resolved.contains("base"));
  EXPECT_EQ(resolved["vehicle"], testing::SeedSpec()["vehicle"]);
  EXPECT_EQ(resolved["study"], study["study"]);
  EXPECT_EQ(LoadSpecDocument(testing::StudiesDir() + "/comfort_vs_road_holding.json"), resolved);
}

TEST(ResolveFileReferences, MakesFromFitAbsoluteAndKeepsTheRest) {
  nlohmann::json spec = testing::SeedSpec();
  spec["vehicle"]["rear"] = {{"cg_distance", 1.803}, {"unsprung_mass", 35.5},
                             {"tyre_stiffness", 175500}, {"from_fit", "fit/fit.json"}};
  const nlohmann::json resolved = ResolveFileReferences(spec, "/some/where");
  EXPECT_EQ(resolved["vehicle"]["rear"]["from_fit"], "/some/where/fit/fit.json");
  nlohmann::json rest = resolved;
  rest["vehicle"]["rear"]["from_fit"] = "fit/fit.json";
  EXPECT_EQ(rest, spec);
  // Wrong types are left for the readers to name.
  spec["vehicle"]["rear"]["from_fit"] = 3;
  EXPECT_EQ(ResolveFileReferences(spec, "/some/where"), spec);
  EXPECT_EQ(ResolveFileReferences(nlohmann::json::array({1}), ""), nlohmann::json::array({1}));
}

TEST(ResolveFileReferences, AMissingBaseIsAnErrorAtBase) {
  nlohmann::json study = {{"base", "nowhere.json"}};
  try {
    ResolveFileReferences(study, testing::StudiesDir());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_TRUE(e.has_pointer());
    EXPECT_EQ(e.pointer(), "/base");
  }
}

// Errors about a value of the spec carry its pointer; errors naming a file carry none.
TEST(InputError, CarriesThePointerOfTheValueItIsAbout) {
  nlohmann::json spec = testing::SeedSpec();
  spec["vehicle"]["front"]["damping"] = -5;
  try {
    ParseDesignSpec(spec, "");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_TRUE(e.has_pointer());
    EXPECT_EQ(e.pointer(), "/vehicle/front/damping");
    EXPECT_EQ(std::string(e.what()).rfind("/vehicle/front/damping: -5 is not allowed", 0), 0u);
  }
  try {
    ParseDesignSpec(nlohmann::json::array(), "");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_TRUE(e.has_pointer());
    EXPECT_EQ(e.pointer(), "");
    EXPECT_EQ(std::string(e.what()).rfind("/: [] is not allowed", 0), 0u);
  }
  try {
    ReadJsonFile("/nonexistent/halfcar.json");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_FALSE(e.has_pointer());
  }
}

}  // namespace
}  // namespace halfcar
