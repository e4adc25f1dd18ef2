#include "study/study_folder.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <memory>
#include <set>
#include <system_error>

#include "base/errors.h"
#include "base/number_text.h"
#include "spec/json_reader.h"

namespace halfcar {

namespace {

namespace fs = std::filesystem;

// The records of a CSV file one at a time (RFC 4180 quoting, as CsvTable writes it), in a
// buffer of fixed size.
class CsvRecords {
 public:
  explicit CsvRecords(const fs::path& file) : file_(file.string()) {
    in_.reset(std::fopen(file_.c_str(), "rb"));
    if (!in_) throw InputError(file_ + ": cannot open file (missing or unreadable)");
  }
  // The next record's fields; false at the end of the file. `bytes` is its length in the file.
  bool Next(std::vector<std::string>& fields, size_t& bytes) {
    fields.clear();
    bytes = 0;
    std::string field;
    bool quoted = false, any = false, after_quote = false;
    int c;
    while ((c = Get()) != EOF) {
      ++bytes;
      any = true;
      if (quoted) {
        if (c == '"') {
          if (Peek() == '"') {
            Get();
            ++bytes;
            field += '"';
          } else {
            quoted = false;
            after_quote = true;
          }
        } else {
          if (c == '\n') ++line_;
          field += static_cast<char>(c);
        }
        continue;
      }
      if (c == '"' && field.empty() && !after_quote) {
        quoted = true;
      } else if (c == ',') {
        fields.push_back(std::move(field));
        field.clear();
        after_quote = false;
      } else if (c == '\n') {
        ++line_;
        if (!field.empty() && field.back() == '\r') field.pop_back();
        fields.push_back(std::move(field));
        return true;
      } else {
        field += static_cast<char>(c);
      }
    }
    if (quoted) throw InputError(file_ + ":" + std::to_string(line_ + 1) + ": unterminated quote");
    if (!any) return false;
    if (!field.empty() && field.back() == '\r') field.pop_back();
    fields.push_back(std::move(field));
    ++line_;
    return true;
  }
  long line() const { return line_; }  // lines read so far
  const std::string& file() const { return file_; }

 private:
  int Get() {
    if (at_ == size_ && !Fill()) return EOF;
    return static_cast<unsigned char>(buffer_[at_++]);
  }
  int Peek() {
    if (at_ == size_ && !Fill()) return EOF;
    return static_cast<unsigned char>(buffer_[at_]);
  }
  bool Fill() {
    size_ = std::fread(buffer_.data(), 1, buffer_.size(), in_.get());
    at_ = 0;
    return size_ > 0;
  }
  struct Closer {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::string file_;
  std::unique_ptr<std::FILE, Closer> in_;
  std::vector<char> buffer_ = std::vector<char>(1 << 20);
  size_t size_ = 0, at_ = 0;
  long line_ = 0;
};

std::vector<std::string> Strings(const nlohmann::json& list, const char* key) {
  std::vector<std::string> out;
  if (!list.is_array()) return out;
  for (const auto& item : list) {
    if (item.is_object() && item.contains(key) && item[key].is_string()) {
      out.push_back(item[key].get<std::string>());
    }
  }
  return out;
}

// The text the CSV files give a number of summary.json.
std::string NumberText(const nlohmann::json& v) {
  return v.is_number() ? FormatNumber(v.get<double>()) : std::string("NaN");
}

// The keys of the designs summary.json and the Pareto tables name.
std::set<std::string> MarkedKeys(const StudyFolder& f) {
  std::set<std::string> keys;
  auto from_values = [&](const nlohmann::json& values, const nlohmann::json* fixed) {
    if (!values.is_object()) return;
    std::vector<std::string> key;
    if (fixed) key.push_back(NumberText(*fixed));
    for (const auto& p : f.variable_paths) key.push_back(values.contains(p) ? NumberText(values[p]) : "NaN");
    keys.insert(DesignKey(key));
  };
  const nlohmann::json& s = f.summary;
  if (s.contains("best") && s["best"].is_object()) from_values(s["best"].value("values", nlohmann::json()), nullptr);
  if (s.contains("result") && s["result"].contains("best")) {
    from_values(s["result"]["best"].value("values", nlohmann::json()), nullptr);
  }
  if (s.contains("runs") && s["runs"].is_array()) {
    for (const auto& run : s["runs"]) {
      if (!run.contains("best") || !run.contains("for_each")) continue;
      const nlohmann::json value = run["for_each"].value("value", nlohmann::json());
      from_values(run["best"].value("values", nlohmann::json()), &value);
    }
  }
  for (const char* stem : {"pareto", "pareto_knee"}) {
    const CsvTable* t = f.Table(stem);
    if (!t) continue;
    std::vector<size_t> columns;
    for (const auto& p : f.variable_paths) {
      const auto it = std::find(t->header.begin(), t->header.end(), p);
      if (it == t->header.end()) break;
      columns.push_back(static_cast<size_t>(it - t->header.begin()));
    }
    if (columns.size() != f.variable_paths.size()) continue;
    for (const auto& row : t->rows) {
      std::vector<std::string> key;
      for (size_t c : columns) key.push_back(row[c]);
      keys.insert(DesignKey(key));
    }
  }
  return keys;
}

}  // namespace

std::string DesignKey(const std::vector<std::string>& values) {
  std::string key;
  for (const auto& v : values) {
    key += v;
    key += '\x1f';
  }
  return key;
}

std::optional<size_t> StudyFolder::Column(const std::string& name) const {
  const auto it = std::find(header.begin(), header.end(), name);
  if (it == header.end()) return std::nullopt;
  return static_cast<size_t>(it - header.begin());
}

const CsvTable* StudyFolder::Table(const std::string& stem) const {
  const auto it = tables.find(stem);
  return it == tables.end() ? nullptr : &it->second;
}

StudyFolder ReadStudyFolder(const fs::path& dir) {
  StudyFolder f;
  f.dir = dir;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw InputError(dir.string() + ": not a directory (expected a study's output folder)");
  }
  const fs::path summary = dir / "summary.json";
  if (!fs::is_regular_file(summary, ec)) {
    throw InputError(summary.string() +
                     ": cannot open file (missing: not the output folder of a finished study)");
  }
  f.summary = ReadJsonFile(summary.string());
  if (!f.summary.is_object()) throw InputError(summary.string() + ": expected a JSON object");
  f.kind = f.summary.value("kind", "");
  const nlohmann::json document = f.summary.value("study", nlohmann::json::object());
  f.study = document.is_object() ? document.value("study", nlohmann::json::object())
                                 : nlohmann::json::object();
  if (!f.study.is_object()) f.study = nlohmann::json::object();
  f.variable_paths = Strings(f.study.value("variables", nlohmann::json()), "path");
  if (f.study.contains("for_each") && f.study["for_each"].is_object() &&
      f.study["for_each"].contains("path") && f.study["for_each"]["path"].is_string()) {
    f.fixed_paths.push_back(f.study["for_each"]["path"].get<std::string>());
  }
  f.objectives = Strings(f.study.value("objectives", nlohmann::json()), "metric");
  f.constraints = Strings(f.study.value("constraints", nlohmann::json()), "metric");

  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const fs::path& p = entry.path();
    if (p.extension() != ".csv" || p.stem() == "evaluations") continue;
    // The _2se copies of the Monte Carlo figures repeat their tables (the report draws the
    // error bars from the standard errors).
    const std::string stem = p.stem().string();
    if (stem.size() > 4 && stem.compare(stem.size() - 4, 4, "_2se") == 0) continue;
    f.tables.emplace(stem, ReadCsv(p.string()));
  }

  const fs::path evaluations = dir / "evaluations.csv";
  const std::set<std::string> marked = MarkedKeys(f);
  std::vector<size_t> key_columns;
  std::optional<size_t> status, evaluation;
  std::vector<size_t> objective_columns;
  std::vector<std::string> fields;
  size_t bytes = 0;

  // Pass 1: the header, the counts, the marked designs' rows and the cloud; the rows too
  // while their text fits the table's budget.
  std::vector<char> keep;  // per row: 2 marked, 1 failed, 0 other (for a sampled table)
  size_t total_bytes = 0;
  {
    CsvRecords records(evaluations);
    if (!records.Next(f.header, bytes)) throw InputError(evaluations.string() + ": empty file (expected a header row)");
    for (const auto& p : f.fixed_paths) {
      if (auto c = f.Column(p)) key_columns.push_back(*c);
    }
    for (const auto& p : f.variable_paths) {
      if (auto c = f.Column(p)) key_columns.push_back(*c);
    }
    status = f.Column("status");
    evaluation = f.Column("evaluation");
    if (!status || !evaluation) {
      throw InputError(evaluations.string() + ":1: no `evaluation` and `status` columns (not a study's evaluations.csv)");
    }
    if (f.kind == "pareto") {
      for (const auto& o : f.objectives) {
        if (auto c = f.Column(o)) objective_columns.push_back(*c);
      }
    }
    const bool fits = fs::file_size(evaluations, ec) <= kReportTableBytes;
    while (records.Next(fields, bytes)) {
      if (fields.size() == 1 && fields[0].empty()) continue;  // a blank last line
      if (fields.size() != f.header.size()) {
        throw InputError(evaluations.string() + ":" + std::to_string(records.line()) + ": " +
                         std::to_string(fields.size()) + " fields (expected " +
                         std::to_string(f.header.size()) + ", as the header)");
      }
      total_bytes += bytes;
      const bool ok = fields[*status] == "ok";
      bool marked_row = false;
      if (ok && !marked.empty()) {
        std::vector<std::string> key;
        for (size_t c : key_columns) key.push_back(fields[c]);
        const std::string k = DesignKey(key);
        if (marked.count(k)) {
          marked_row = true;
          f.marked.emplace(k, fields);
        }
      }
      if (!ok) ++f.failed;
      keep.push_back(static_cast<char>(marked_row ? 2 : ok ? 0 : 1));
      if (ok && objective_columns.size() == f.objectives.size() && objective_columns.size() >= 2) {
        std::vector<std::string> point{fields[*evaluation]};
        for (size_t c : objective_columns) point.push_back(fields[c]);
        f.cloud.push_back(std::move(point));
      }
      if (fits) f.table_rows.push_back(fields);
      ++f.evaluations;
    }
  }
  if (f.cloud.size() > kReportCloudPoints) {
    std::vector<std::vector<std::string>> sample;
    const double step = static_cast<double>(f.cloud.size()) / kReportCloudPoints;
    for (size_t j = 0; j < kReportCloudPoints; ++j) {
      sample.push_back(std::move(f.cloud[static_cast<size_t>(static_cast<double>(j) * step)]));
    }
    f.cloud = std::move(sample);
    f.cloud_sampled = true;
  }
  if (total_bytes <= kReportTableBytes) {
    if (static_cast<long>(f.table_rows.size()) == f.evaluations) return f;
  }
  // Pass 2: a sample within the budget: the marked rows, the failed ones (every k-th of them
  // if they alone would take more than half of it), and every k-th of the others.
  f.table_rows.clear();
  f.sampled = true;
  const double mean = f.evaluations > 0 ? static_cast<double>(total_bytes) / f.evaluations : 1.0;
  long room = std::max(1L, static_cast<long>(kReportTableBytes / std::max(mean, 1.0)));
  const long marked_rows = static_cast<long>(std::count(keep.begin(), keep.end(), 2));
  const long failed_rows = static_cast<long>(std::count(keep.begin(), keep.end(), 1));
  const long other_rows = f.evaluations - marked_rows - failed_rows;
  room = std::max(0L, room - marked_rows);
  auto stride_for = [](long count, long slots) {
    return slots > 0 ? std::max(1L, (count + slots - 1) / slots) : count + 1;
  };
  const long failed_stride = stride_for(failed_rows, std::min(failed_rows, std::max(room / 2, room - other_rows)));
  room = std::max(0L, room - (failed_rows + failed_stride - 1) / failed_stride);
  const long other_stride = stride_for(other_rows, room);
  CsvRecords records(evaluations);
  records.Next(fields, bytes);
  long row = 0, failed_seen = 0, other_seen = 0;
  while (records.Next(fields, bytes)) {
    if (fields.size() == 1 && fields[0].empty()) continue;
    const char k = keep[static_cast<size_t>(row++)];
    if (k == 2 || (k == 1 && failed_seen++ % failed_stride == 0) ||
        (k == 0 && other_seen++ % other_stride == 0)) {
      f.table_rows.push_back(fields);
    }
  }
  return f;
}

}  // namespace halfcar
