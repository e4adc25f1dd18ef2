#pragma once
// Shared by the study tests: the seed vehicle as a design document and small study builders.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/seed_vehicle.h"

namespace halfcar::testing {


// A study over the seed vehicle with the given study block (design inline).
inline nlohmann::json StudyWith(const nlohmann::json& study_block, const std::string& name = "t") {
  nlohmann::json doc = SeedSpec();
  doc["name"] = name;
  doc["study"] = study_block;
  return doc;
}

inline std::filesystem::path FreshDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("halfcar_study_test_" + std::to_string(::getpid())) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// Writes `doc` as DIR/NAME (pretty-printed) and returns the path.
inline std::filesystem::path WriteJsonFile(const std::filesystem::path& dir, const std::string& name,
                                           const nlohmann::json& doc) {
  const std::filesystem::path file = dir / name;
  std::ofstream(file) << doc.dump(2);
  return file;
}

// A CSV file as rows of fields (no quoting: the study writes none).
using CsvRows = std::vector<std::vector<std::string>>;
inline CsvRows ReadCsv(const std::filesystem::path& file) {
  std::ifstream in(file);
  CsvRows rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> row;
    std::stringstream ss(line);
    std::string field;
    while (std::getline(ss, field, ',')) row.push_back(field);
    rows.push_back(row);
  }
  return rows;
}

}  // namespace halfcar::testing
