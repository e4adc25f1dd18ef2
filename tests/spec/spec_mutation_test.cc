// Deterministic mutation test of every input reader (the fuzz targets' contract, in seconds):
// the shipped specs and loop files, mutated by key deletions, renames, type swaps, extreme
// numbers, deep nesting, truncation, byte flips and byte-order marks, must each end as the CLI
// may end: exit 0, 2 or 3 with one to three lines, never an internal error or a signal.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_runner.h"
#include "support/design_campaign.h"
#include "support/reader_outcome.h"

namespace halfcar::testing {
namespace {

using nlohmann::json;

const std::string kStudies = std::string(HALFCAR_SOURCE_DIR) + "/studies";

// Every JSON Pointer of `value` (containers and leaves), depth first.
void Pointers(const json& value, const std::string& at, std::vector<std::string>* out) {
  out->push_back(at);
  if (value.is_object()) {
    for (auto it = value.begin(); it != value.end(); ++it) {
      Pointers(it.value(), at + "/" + it.key(), out);
    }
  } else if (value.is_array()) {
    for (size_t i = 0; i < value.size(); ++i) Pointers(value[i], at + "/" + std::to_string(i), out);
  }
}

class Mutator {
 public:
  explicit Mutator(std::uint64_t key) : random_(key) {}

  size_t Below(size_t n) { return static_cast<size_t>(random_.Next() % n); }

  // One structural change of `document`; returns its text.
  std::string MutateJson(json document) {
    const int changes = Below(4) == 0 ? 2 : 1;
    for (int c = 0; c < changes; ++c) MutateOnce(&document);
    return document.dump(1);
  }

  // One numeric field of `document` set to an extreme value: most such specs still parse, so
  // these reach the validation of ranges and the solver.
  std::string MutateNumber(json document) {
    std::vector<std::string> pointers, numbers;
    Pointers(document, "", &pointers);
    for (const auto& p : pointers) {
      if (document[json::json_pointer(p)].is_number()) numbers.push_back(p);
    }
    SetExtreme(&document[json::json_pointer(numbers[Below(numbers.size())])]);
    return document.dump(1);
  }

  // One change of the text itself.
  std::string MutateText(std::string text) {
    switch (Below(5)) {
      case 0:  // truncation
        return text.substr(0, Below(text.size() + 1));
      case 1:  // byte-order marks: UTF-8 (allowed), UTF-16 LE and BE (not), one inside the text
        switch (Below(4)) {
          case 0: return "\xEF\xBB\xBF" + text;
          case 1: return "\xFF\xFE" + text;
          case 2: return "\xFE\xFF" + text;
          default: return text.insert(Below(text.size() + 1), "\xEF\xBB\xBF");
        }
      case 2:  // a few random bytes
        for (int k = 0; k < 1 + static_cast<int>(Below(4)) && !text.empty(); ++k) {
          text[Below(text.size())] = static_cast<char>(Below(256));
        }
        return text;
      case 3:  // a line removed or repeated
      {
        std::vector<std::string> lines;
        std::istringstream in(text);
        for (std::string line; std::getline(in, line);) lines.push_back(line);
        if (lines.empty()) return text;
        const size_t i = Below(lines.size());
        if (random_.Coin()) {
          lines.erase(lines.begin() + static_cast<long>(i));
        } else {
          lines.insert(lines.begin() + static_cast<long>(i), lines[i]);
        }
        std::string joined;
        for (const auto& line : lines) joined += line + "\n";
        return joined;
      }
      default:  // a number spelt beyond the double range, or a NUL byte
        return text.insert(Below(text.size() + 1), random_.Coin() ? "1e999" : std::string(1, '\0'));
    }
  }

  // A CSV cell replaced by an extreme or malformed value.
  std::string MutateCsvCell(std::string text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    if (lines.size() < 2) return text;
    static const std::vector<std::string> kCells = {
        "",     "nan",   "inf",  "-inf", "1e999", "1e308", "-1e308", "5e-324", "0x10",
        "1,2",  "+",     "--1",  "1e",   "t",     " 7 ",   "0",      "\"3\"",  "1e-300"};
    const size_t row = Below(lines.size());
    std::vector<std::string> cells;
    std::istringstream row_in(lines[row]);
    for (std::string cell; std::getline(row_in, cell, ',');) cells.push_back(cell);
    if (cells.empty()) return text;
    cells[Below(cells.size())] = kCells[Below(kCells.size())];
    std::string joined_row;
    for (size_t i = 0; i < cells.size(); ++i) joined_row += (i ? "," : "") + cells[i];
    lines[row] = joined_row;
    std::string joined;
    for (const auto& line : lines) joined += line + "\n";
    return joined;
  }

 private:
  void MutateOnce(json* document) {
    std::vector<std::string> pointers;
    Pointers(*document, "", &pointers);
    const json::json_pointer at(pointers[Below(pointers.size())]);
    json& node = (*document)[at];
    switch (Below(5)) {
      case 0:  // delete a key or an element
      {
        if (at.empty()) return;
        json& parent = (*document)[at.parent_pointer()];
        if (parent.is_object()) {
          parent.erase(at.back());
        } else {
          parent.erase(std::stoul(at.back()));
        }
        return;
      }
      case 1:  // rename a key: a typo, a case change or a suffix
      {
        if (at.empty() || !(*document)[at.parent_pointer()].is_object()) return;
        json& parent = (*document)[at.parent_pointer()];
        std::string key = at.back();
        if (!key.empty()) {
          switch (Below(3)) {
            case 0: key.erase(Below(key.size()), 1); break;
            case 1: key[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(key[0]))); break;
            default: key += "s"; break;
          }
        }
        json moved = parent[at.back()];
        parent.erase(at.back());
        parent[key] = std::move(moved);
        return;
      }
      case 2:  // a value of another type
      {
        static const json kOthers[] = {"text", nullptr, true, json::array(), json::object(),
                                       json::array({1, 2}), json::object({{"a", 1}}), 0, "A"};
        node = kOthers[Below(std::size(kOthers))];
        return;
      }
      case 3:  // an extreme number
        SetExtreme(&node);
        return;
      default:  // deep nesting, within and beyond the parser's limit
      {
        const int depth = random_.Coin() ? 8 : 80;
        for (int d = 0; d < depth; ++d) node = json::array({node});
        return;
      }
    }
  }

  void SetExtreme(json* node) {
    static const double kNumbers[] = {
        0.0,  -0.0, -1.0, 1e-300, 5e-324, 1e300, -1e300, std::numeric_limits<double>::max(),
        1e9,  -1e9, 1e15, 1e-15,  3.5,    1e18,  2.0,    1e6, 0.5, 1e-9, 1e4, 100.0};
    if (Below(8) == 0) {
      *node = std::uint64_t{9007199254740993};  // 2^53 + 1
    } else {
      *node = kNumbers[Below(std::size(kNumbers))];
    }
  }

  CampaignRandom random_;
};

struct Tally {
  std::map<int, int> exits;
  std::string Summary() const {
    std::string s;
    for (const auto& [code, count] : exits) s += " exit " + std::to_string(code) + ": " + std::to_string(count);
    return s;
  }
  void Check(InputReader reader, const std::string& text, const std::string& what) {
    const ReaderOutcome outcome = ReadLikeTheCli(reader, text, kStudies);
    ++exits[outcome.exit_code];
    // HALFCAR_MUTATION_LOG=1 lists the numerical failures, to see which ones mutants reach.
    if (std::getenv("HALFCAR_MUTATION_LOG") && outcome.exit_code == 3) {
      std::cout << outcome.message << "\n";
    }
    const std::string violation = ContractViolation(outcome);
    EXPECT_EQ(violation, "") << what << "\n--- input (first 400 bytes) ---\n"
                             << text.substr(0, 400);
  }
};

TEST(SpecMutation, DesignSpecsEvaluateOrFailCleanly) {
  const json seed = json::parse(ReadWholeFile(kStudies + "/seed_vehicle.json"));
  Mutator mutate(101);
  Tally tally;
  for (int i = 0; i < 300; ++i) {
    tally.Check(InputReader::kDesign, mutate.MutateJson(seed), "design mutant " + std::to_string(i));
  }
  for (int i = 0; i < 300; ++i) {
    tally.Check(InputReader::kDesign, mutate.MutateNumber(seed),
                "design number mutant " + std::to_string(i));
  }
  for (int i = 0; i < 100; ++i) {
    tally.Check(InputReader::kDesign, mutate.MutateText(seed.dump(1)),
                "design text mutant " + std::to_string(i));
  }
  std::cout << "design mutants:" << tally.Summary() << "\n";
  // The mutants reach past the parser: some are still designs that evaluate.
  EXPECT_GT(tally.exits[0], 60) << tally.Summary();
  EXPECT_GT(tally.exits[2], 300) << tally.Summary();
}

TEST(SpecMutation, StudySpecsValidateOrFailCleanly) {
  Mutator mutate(202);
  Tally tally;
  for (const char* name : {"seed_paper", "comfort_vs_road_holding", "preview_per_speed",
                           "iso_comfort_vs_road_holding", "driver_comfort_iso_weighted"}) {
    const json study = json::parse(ReadWholeFile(kStudies + "/" + name + ".json"));
    for (int i = 0; i < 80; ++i) {
      tally.Check(InputReader::kStudy, mutate.MutateJson(study), std::string(name) + " mutant");
    }
    for (int i = 0; i < 40; ++i) {
      tally.Check(InputReader::kStudy, mutate.MutateNumber(study), std::string(name) + " number mutant");
    }
    for (int i = 0; i < 20; ++i) {
      tally.Check(InputReader::kStudy, mutate.MutateText(study.dump(1)),
                  std::string(name) + " text mutant");
    }
  }
  std::cout << "study mutants:" << tally.Summary() << "\n";
  EXPECT_GT(tally.exits[0], 20) << tally.Summary();
  EXPECT_GT(tally.exits[2], 200) << tally.Summary();
}

TEST(SpecMutation, FitSpecsAndLoopFilesReadOrFailCleanly) {
  const json fit = json::parse(ReadWholeFile(kStudies + "/fit_example.json"));
  Mutator mutate(303);
  Tally tally;
  for (int i = 0; i < 150; ++i) tally.Check(InputReader::kFit, mutate.MutateJson(fit), "fit mutant");
  for (int i = 0; i < 50; ++i) tally.Check(InputReader::kFit, mutate.MutateNumber(fit), "fit number mutant");
  for (int i = 0; i < 50; ++i) {
    tally.Check(InputReader::kFit, mutate.MutateText(fit.dump(1)), "fit text mutant");
  }
  const std::string loop = ReadWholeFile(std::string(HALFCAR_SOURCE_DIR) + "/data/fit/loop_5mm_0.5Hz.csv");
  for (int i = 0; i < 150; ++i) {
    tally.Check(InputReader::kLoopCsv, mutate.MutateCsvCell(loop), "loop cell mutant");
  }
  for (int i = 0; i < 100; ++i) {
    tally.Check(InputReader::kLoopCsv, mutate.MutateText(loop), "loop text mutant");
  }
  std::cout << "fit and loop mutants:" << tally.Summary() << "\n";
  EXPECT_GT(tally.exits[0], 50) << tally.Summary();
  EXPECT_GT(tally.exits[2], 150) << tally.Summary();
}

// The same contract through the real process: exit code, stderr lines, no signal.
TEST(SpecMutation, TheExecutableKeepsTheContractOnMutants) {
  const json seed = json::parse(ReadWholeFile(kStudies + "/seed_vehicle.json"));
  Mutator mutate(404);
  for (int i = 0; i < 16; ++i) {
    const std::string text = i % 2 ? mutate.MutateJson(seed) : mutate.MutateText(seed.dump(1));
    const std::string file = WriteTempFile("mutant_" + std::to_string(i) + ".json", text);
    const CliResult r = RunHalfcar("evaluate " + file);
    const ReaderOutcome in_process = ReadLikeTheCli(InputReader::kDesign, text, kStudies);
    EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 2 || r.exit_code == 3) << r.exit_code << r.err;
    EXPECT_EQ(r.exit_code, in_process.exit_code) << r.err;
    if (r.exit_code != 0) {
      const auto lines = std::count(r.err.begin(), r.err.end(), '\n');
      EXPECT_TRUE(lines >= 1 && lines <= 3) << r.err;
      EXPECT_EQ(r.out, "");  // no half-written result
    }
    std::filesystem::remove(file);
  }
}

}  // namespace
}  // namespace halfcar::testing
