// `halfcar evaluate` end to end: output document, and one test per class of bad input
// (exit code 2, one line naming the JSON path, the value and what is allowed, no output file).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_runner.h"
#include "spec/json_reader.h"
#include "support/seed_vehicle.h"
#include "support/study_builders.h"

namespace halfcar {
namespace {

using nlohmann::json;
using testing::RunHalfcar;
using testing::WriteTempFile;

using testing::SeedSpec;

TEST(EvaluateCli, WritesTheDocumentedKeysAndEchoesSpecAndVersion) {
  const std::string out = WriteTempFile("evaluate_out.json", "");
  std::filesystem::remove(out);
  const auto r = RunHalfcar("evaluate " + std::string(HALFCAR_SOURCE_DIR) +
                            "/studies/seed_vehicle.json -o " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = ReadJsonFile(out);
  for (const char* axle : {"front", "rear"}) {
    for (const char* key : {"tyre_deflection", "suspension_stroke", "control_force",
                            "hysteretic_displacement"}) {
      EXPECT_GT(doc["rms"][axle][key].get<double>(), 0.0) << axle << key;
    }
  }
  EXPECT_GT(doc["rms"]["body"]["heave_acceleration"].get<double>(), 0.0);
  EXPECT_GT(doc["rms"]["body"]["pitch_acceleration"].get<double>(), 0.0);
  EXPECT_GT(doc["performance_index"].get<double>(), 0.0);
  EXPECT_GT(doc["linearization"]["iterations"].get<int>(), 0);
  EXPECT_LT(doc["linearization"]["front"]["K_eq"].get<double>(), 0.0);
  EXPECT_EQ(doc["spec"], SeedSpec());
  EXPECT_FALSE(doc["version"].get<std::string>().empty());

  // Every output `halfcar outputs` lists for evaluate is in the document (the seed vehicle
  // has no points and no rattle spaces: <axle> is front and rear, <place> cg), and every
  // number in it has its unit under the same pointer.
  const auto listed = RunHalfcar("outputs --format json");
  ASSERT_EQ(listed.exit_code, 0) << listed.err;
  int checked = 0;
  for (const json& row : json::parse(listed.out)) {
    const std::string name = row["name"];
    const auto commands = row["commands"].get<std::vector<std::string>>();
    if (std::find(commands.begin(), commands.end(), "evaluate") == commands.end() ||
        name.find("<point>") != std::string::npos || name.find("/working_space/") == 0) {
      continue;
    }
    std::vector<std::string> pointers;
    for (const char* instance : {"front", "rear", "cg"}) {
      std::string p = name;
      for (const char* placeholder : {"<axle>", "<place>"}) {
        if (const size_t at = p.find(placeholder); at != std::string::npos) {
          if ((std::string(placeholder) == "<axle>") == (std::string(instance) == "cg")) continue;
          p.replace(at, std::string(placeholder).size(), instance);
        }
      }
      if (p.find('<') == std::string::npos &&
          std::find(pointers.begin(), pointers.end(), p) == pointers.end()) {
        pointers.push_back(p);
      }
    }
    for (const std::string& p : pointers) {
      SCOPED_TRACE(p);
      ASSERT_TRUE(doc.contains(json::json_pointer(p)));
      ++checked;
      const json& value = doc.at(json::json_pointer(p));
      if (row["kind"] == "label") {
        const auto labels = row["labels"].get<std::vector<std::string>>();
        EXPECT_NE(std::find(labels.begin(), labels.end(), value.get<std::string>()), labels.end());
      } else if (row["kind"] != "matrix") {
        EXPECT_TRUE(value.is_number());
        EXPECT_EQ(doc["units"][p], row["unit"]);
      }
    }
  }
  EXPECT_GE(checked, 50);  // 53 outputs of 32 rows
}

TEST(EvaluateCli, PassiveLawNeedsNoWeightsAndOmitsPerformanceIndex) {
  json spec = SeedSpec();
  spec["control"] = {{"law", "passive"}};
  const auto r = RunHalfcar("evaluate " + WriteTempFile("passive.json", spec.dump()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = json::parse(r.out);
  EXPECT_FALSE(doc.contains("performance_index"));
  EXPECT_EQ(doc["rms"]["front"]["control_force"].get<double>(), 0.0);
}

// Start-up is dominated by what the dynamic linker loads and initialises: pagmo2 alone (with
// boost serialization and TBB) was about 26 ms of a 45 ms `halfcar evaluate`, and Ipopt,
// Ceres's sparse back ends, SLICOT with LAPACK and Open MPI most of the rest. The executable
// loads none of them; each comes as a plugin when a command needs it. A property of how the
// release executable is linked (--as-needed, src/cli/CMakeLists.txt), which the sanitizer
// build, linked without it, does not share: tested in the release build only.
#ifndef __SANITIZE_ADDRESS__
TEST(EvaluateCli, TheExecutableLoadsNoLibraryOnlyAPluginNeeds) {
  // With LD_TRACE_LOADED_OBJECTS the dynamic linker lists what it would load (as ldd does)
  // instead of running the program.
  const std::string command =
      std::string("LD_TRACE_LOADED_OBJECTS=1 ") + HALFCAR_BINARY + " --help 2>&1";
  std::string loaded;
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  char buffer[4096];
  while (fgets(buffer, sizeof buffer, pipe)) loaded += buffer;
  pclose(pipe);
  ASSERT_NE(loaded.find("libstdc++"), std::string::npos) << loaded;
  EXPECT_EQ(loaded.find("libpagmo"), std::string::npos) << loaded;
  EXPECT_EQ(loaded.find("libboost_serialization"), std::string::npos) << loaded;
  EXPECT_EQ(loaded.find("libtbb"), std::string::npos) << loaded;
  for (const char* library : {"libipopt", "libdmumps", "libceres", "libcholmod", "libspqr",
                              "libglog", "libslicot", "liblapack", "libblas", "libgfortran",
                              "libmpi", "libopen-pal", "libhwloc"}) {
    EXPECT_EQ(loaded.find(library), std::string::npos) << library << " in\n" << loaded;
  }
}
#endif

// The loader never looks in the working directory (an empty RUNPATH entry, as CMake's build
// tree once had, means just that): a file there named like a library the executable needs is
// not loaded in its place.
TEST(EvaluateCli, LibrariesAreNotLookedForInTheWorkingDirectory) {
  const std::filesystem::path dir = testing::FreshDir("cli_no_cwd_libraries");
  for (const char* name : {"libsqlite3.so.0", "libfftw3.so.3", "libstdc++.so.6"}) {
    std::ofstream(dir / name) << "not a shared object";
  }
  const std::string command =
      "cd '" + dir.string() + "' && " + HALFCAR_BINARY + " --version 2>&1";
  std::string output;
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  char buffer[4096];
  while (fgets(buffer, sizeof buffer, pipe)) output += buffer;
  const int status = pclose(pipe);
  EXPECT_EQ(status, 0) << output;
  EXPECT_EQ(output.rfind("halfcar ", 0), 0u) << output;
}

TEST(EvaluateCli, HelpExplainsTheCommand) {
  const auto r = RunHalfcar("evaluate --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("spec"), std::string::npos);
  EXPECT_NE(r.out.find("--output"), std::string::npos);
}

struct BadInput {
  const char* name;
  std::function<std::string()> make_spec_text;  // file contents
  const char* expected;                         // exact one-line message after the prefix
};

// ctest lists each case by its name, not by the bytes of the struct.
void PrintTo(const BadInput& input, std::ostream* os) { *os << input.name; }

json With(const std::string& pointer, const json& value) {
  json spec = SeedSpec();
  spec[json::json_pointer(pointer)] = value;
  return spec;
}

json Without(const std::string& parent, const std::string& key) {
  json spec = SeedSpec();
  spec[json::json_pointer(parent)].erase(key);
  return spec;
}

// The seed spec on an ISO 8608 class road instead of its roughness.
json ClassRoad(const std::string& road_class) {
  json spec = Without("/road", "roughness");
  spec["road"]["iso8608_class"] = road_class;
  return spec;
}

class EvaluateBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(EvaluateBadInput, ExitsWithCode2AndOneLineNamingPathValueAndRule) {
  const BadInput& c = GetParam();
  const std::string spec = WriteTempFile(std::string(c.name) + ".json", c.make_spec_text());
  const std::string out = spec + ".result.json";
  std::filesystem::remove(out);
  const auto r = RunHalfcar("evaluate " + spec + " -o " + out);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err, "halfcar evaluate: error: " + std::string(c.expected) + "\n");
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(out + ".partial"));
}

INSTANTIATE_TEST_SUITE_P(
    EveryClass, EvaluateBadInput,
    ::testing::Values(
        BadInput{"missing_key", [] { return Without("/vehicle/front", "damping").dump(); },
                 "/vehicle/front/damping: missing (required in /vehicle/front)"},
        BadInput{"unknown_key", [] { return With("/road/roughnes", 1e-5).dump(); },
                 "/road/roughnes: unknown key (not part of the spec; check spelling)"},
        BadInput{"wrong_type", [] { return With("/vehicle/sprung_mass", "730").dump(); },
                 "/vehicle/sprung_mass: \"730\" is not allowed (expected a finite number in [1, 1000000], "
                 "found a string)"},
        BadInput{"zero_mass", [] { return With("/vehicle/front/unsprung_mass", 0).dump(); },
                 "/vehicle/front/unsprung_mass: 0 is not allowed (expected a finite number in [0.01, 100000])"},
        BadInput{"negative_inertia", [] { return With("/vehicle/pitch_inertia", -1).dump(); },
                 "/vehicle/pitch_inertia: -1 is not allowed (expected a finite number in [0.01, 100000000])"},
        BadInput{"zero_stiffness", [] { return With("/vehicle/rear/tyre_stiffness", 0).dump(); },
                 "/vehicle/rear/tyre_stiffness: 0 is not allowed (expected a finite number in [100, 1000000000])"},
        BadInput{"zero_speed", [] { return With("/road/speed", 0).dump(); },
                 "/road/speed: 0 is not allowed (expected a finite number in (0, 150])"},
        BadInput{"negative_roughness", [] { return With("/road/roughness", -1e-5).dump(); },
                 "/road/roughness: -1e-05 is not allowed (expected a finite number in (0, 0.1])"},
        BadInput{"zero_control_weight",
                 [] { return With("/control/weights/rear/control_force", 0).dump(); },
                 "/control/weights/rear/control_force: 0 is not allowed (expected a finite "
                 "number in [1e-16, 1000000])"},
        BadInput{"negative_damping", [] { return With("/vehicle/front/damping", -5).dump(); },
                 "/vehicle/front/damping: -5 is not allowed (expected a finite number in [0, "
                 "10000000])"},
        BadInput{"negative_state_weight",
                 [] { return With("/control/weights/front/tyre_deflection", -1).dump(); },
                 "/control/weights/front/tyre_deflection: -1 is not allowed (expected a finite "
                 "number in [0, 10000000000])"},
        BadInput{"alpha_above_one", [] { return With("/vehicle/rear/alpha", 1.5).dump(); },
                 "/vehicle/rear/alpha: 1.5 is not allowed (expected a finite number in [0, 1])"},
        BadInput{"huge_exponent", [] { return With("/vehicle/rear/bouc_wen/n", 1e9).dump(); },
                 "/vehicle/rear/bouc_wen/n: 1000000000.0 is not allowed (expected a finite number "
                 "in [1, 20])"},
        BadInput{"exponent_below_one", [] { return With("/vehicle/front/bouc_wen/n", 0.5).dump(); },
                 "/vehicle/front/bouc_wen/n: 0.5 is not allowed (expected a finite number in "
                 "[1, 20])"},
        BadInput{"negative_preview", [] { return With("/control/preview_distance", -2).dump(); },
                 "/control/preview_distance: -2 is not allowed (expected a finite number in [0, 500])"},
        BadInput{"mixing_above_one",
                 [] { return With("/linearization/anderson_mixing", 1.5).dump(); },
                 "/linearization/anderson_mixing: 1.5 is not allowed (expected a finite number "
                 "in (0, 1])"},
        BadInput{"unknown_law", [] { return With("/control/law", "skyhook").dump(); },
                 "/control/law: \"skyhook\" is not allowed (expected one of \"passive\", "
                 "\"preview_lqr\")"},
        BadInput{"unknown_road_class",
                 [] { return ClassRoad("J").dump(); },
                 "/road/iso8608_class: \"J\" is not allowed (expected one of \"A\", \"B\", "
                 "\"C\", \"D\", \"E\", \"F\", \"G\", \"H\")"},
        BadInput{"roughness_and_class", [] { return With("/road/iso8608_class", "C").dump(); },
                 "/road/iso8608_class: \"C\" is not allowed (expected no class beside "
                 "\"roughness\": give exactly one of the two)"},
        BadInput{"neither_roughness_nor_class", [] { return Without("/road", "roughness").dump(); },
                 "/road: neither \"roughness\" (c [m]) nor \"iso8608_class\" (\"A\" ... \"H\") "
                 "is given: exactly one is required"},
        BadInput{"zero_rattle_space", [] { return With("/vehicle/front/rattle_space", 0).dump(); },
                 "/vehicle/front/rattle_space: 0 is not allowed (expected a finite number in (0, 10])"},
        BadInput{"negative_rattle_space",
                 [] { return With("/vehicle/rear/rattle_space", -0.01).dump(); },
                 "/vehicle/rear/rattle_space: -0.01 is not allowed (expected a finite number in (0, 10])"},
        BadInput{"duplicate_point",
                 [] {
                   return With("/vehicle/points", json::parse(R"([{"name": "driver", "x": 0.3},
                                                                 {"name": "driver", "x": -0.5}])"))
                       .dump();
                 },
                 "/vehicle/points/1/name: \"driver\" is not allowed (expected a name no other "
                 "point has)"},
        BadInput{"point_outside_the_body",
                 [] {
                   return With("/vehicle/points", json::parse(R"([{"name": "tow_bar", "x": -5}])")).dump();
                 },
                 // Seed: a = 1.011 m, b = 1.803 m, wheelbase 2.814 m.
                 "/vehicle/points/0/x: -5 is not allowed (expected a finite number in [-4.617, "
                 "3.825])"},
        BadInput{"point_named_cg",
                 [] { return With("/vehicle/points", json::parse(R"([{"name": "cg", "x": 0}])")).dump(); },
                 "/vehicle/points/0/name: \"cg\" is not allowed (expected a name other than "
                 "\"cg\" (the centre of gravity's))"},
        BadInput{"misspelt_required_key",
                 [] {
                   json spec = Without("/vehicle/front", "damping");
                   spec["vehicle"]["front"]["dampng"] = 1000;
                   return spec.dump();
                 },
                 "/vehicle/front/dampng: unknown key (did you mean \"damping\"? it is required "
                 "in /vehicle/front)"},
        BadInput{"misspelt_optional_key", [] { return With("/vehicle/rear/rattle_spce", 0.02).dump(); },
                 "/vehicle/rear/rattle_spce: unknown key (did you mean \"rattle_space\"?)"},
        BadInput{"point_without_x",
                 [] { return With("/vehicle/points", json::parse(R"([{"name": "driver"}])")).dump(); },
                 "/vehicle/points/0/x: missing (required in /vehicle/points/0)"}),
    [](const ::testing::TestParamInfo<BadInput>& info) { return std::string(info.param.name); });

TEST(EvaluateCli, ReportsRideMeasuresAndTheResolvedRoad) {
  json spec = ClassRoad("C");
  spec["vehicle"]["points"] = json::parse(R"([{"name": "driver", "x": 0.3}])");
  spec["vehicle"]["front"]["rattle_space"] = 0.01;
  const std::string file = WriteTempFile("evaluate_class_c.json", spec.dump());
  const auto r = RunHalfcar("evaluate " + file);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = json::parse(r.out);
  // Class C: Gd(n0) = 256e-6 m^3, c = pi n0^2 Gd(n0).
  EXPECT_DOUBLE_EQ(doc["road"]["roughness"].get<double>(), M_PI * 0.01 * 256e-6);
  EXPECT_EQ(doc["road"]["iso8608_class"], "C");
  for (const char* p : {"/rms/body/heave_acceleration_weighted", "/rms/body/pitch_acceleration_weighted",
                        "/rms/points/driver/vertical_acceleration",
                        "/rms/points/driver/vertical_acceleration_weighted", "/comfort/cg/total_value",
                        "/comfort/driver/total_value", "/road_holding/front/static_load",
                        "/road_holding/rear/dynamic_load", "/road_holding/rear/dynamic_load_coefficient",
                        "/road_holding/front/lift_off_probability",
                        "/working_space/front/exceedance_probability",
                        "/working_space/front/bump_stop_hits_per_km"}) {
    EXPECT_TRUE(doc.contains(json::json_pointer(p)) && doc[json::json_pointer(p)].is_number()) << p;
  }
  EXPECT_TRUE(doc["comfort"]["driver"]["reaction"].is_string());
  EXPECT_FALSE(doc["working_space"].contains("rear"));  // no rattle space given there
  // The seed's own roughness (1e-5 m) is reported as the class whose band holds it.
  const auto seed = RunHalfcar("evaluate " + std::string(HALFCAR_SOURCE_DIR) + "/studies/seed_vehicle.json");
  ASSERT_EQ(seed.exit_code, 0) << seed.err;
  EXPECT_EQ(json::parse(seed.out)["road"]["iso8608_class"], "C");
}

TEST(EvaluateCli, MalformedJsonNamesFileAndPosition) {
  const std::string spec = WriteTempFile("malformed2.json", "{\"vehicle\": {");
  const auto r = RunHalfcar("evaluate " + spec);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("halfcar evaluate: error: " + spec + ": malformed JSON: parse error at line 1", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
}

TEST(EvaluateCli, OverflowingNumberIsRejectedAsMalformed) {
  std::string text = SeedSpec().dump();
  const std::string key = "\"sprung_mass\":730";
  text.replace(text.find(key), key.size(), "\"sprung_mass\":1e999");
  const std::string spec = WriteTempFile("infinite.json", text);
  const auto r = RunHalfcar("evaluate " + spec);
  EXPECT_EQ(r.exit_code, 2);
  // The one-line file: the column is the number's offset in it, plus one.
  const std::string column = std::to_string(text.find("1e999") + 1);
  EXPECT_EQ(r.err, "halfcar evaluate: error: " + spec +
                       ": malformed JSON: number overflow parsing '1e999' at line 1, column " +
                       column + " (numbers must be finite doubles)\n");
}

TEST(EvaluateCli, MissingFileIsNamed) {
  const auto r = RunHalfcar("evaluate /nonexistent/spec.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "halfcar evaluate: error: /nonexistent/spec.json: cannot open file (missing "
                   "or unreadable)\n");
}

// A directory in place of the spec is bad input (exit 2), not an internal error (exit 1).
TEST(EvaluateCli, DirectoryInPlaceOfTheSpecIsNamed) {
  const std::string dir = std::string(HALFCAR_SOURCE_DIR) + "/studies";
  const auto r = RunHalfcar("evaluate " + dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "halfcar evaluate: error: " + dir +
                       ": cannot open file (a directory, not a JSON file)\n");
}

TEST(EvaluateCli, SolverFailureExitsWithCode3AndSaysWhatFailed) {
  json spec = SeedSpec();
  spec["linearization"] = {{"max_iterations", 2}};
  const auto r = RunHalfcar("evaluate " + WriteTempFile("few_iterations.json", spec.dump()));
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.err.rfind("halfcar evaluate: solver failed: statistical linearization did not "
                        "converge: 2 iterations, last relative change ", 0), 0u) << r.err;
  EXPECT_TRUE(r.out.empty());
}

}  // namespace
}  // namespace halfcar
