// halfcar._core: the library's document routes for Python (report/documents.h,
// study/study_runner.h, spec/spec_document.h), with Python objects in and out. Every call
// converts its Python input to JSON while holding the GIL, then releases the GIL for the whole
// computation, so threads of one interpreter evaluate designs in parallel. The public API, its
// docstrings and the result object are in halfcar/__init__.py.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/errors.h"
#include "base/version.h"
#include "report/comparison.h"
#include "report/csv_table.h"
#include "report/documents.h"
#include "report/output_reference.h"
#include "report/simulation_report.h"
#include "spec/design_pointer.h"
#include "spec/json_reader.h"
#include "spec/spec_document.h"
#include "study/study_charts.h"
#include "study/study_folder.h"
#include "study/study_runner.h"

namespace py = pybind11;

namespace halfcar {
namespace {

// ---- Python <-> JSON ------------------------------------------------------------------------

// Where the conversion is, rendered only for a message: keys are views of the dict's own
// key strings, alive while the conversion runs.
struct JsonPath {
  struct Token {
    std::string_view key;
    long index = -1;
  };
  std::vector<Token> tokens;

  std::string Text(size_t limit = 200) const {
    std::string out;
    for (const Token& t : tokens) {
      out += '/';
      out += t.index >= 0 ? std::to_string(t.index) : PointerToken(t.key);
      if (out.size() > limit) return out.substr(0, limit) + "...";
    }
    return out.empty() ? "/" : out;
  }
};

// Deeper documents are no specs; the limit keeps the recursion off the stack's end.
constexpr size_t kMaxDepth = 256;

nlohmann::json ToJson(const py::handle& value, JsonPath& path) {
  if (path.tokens.size() > kMaxDepth) {
    throw py::value_error("spec value at " + path.Text(60) + ": nested deeper than " +
                          std::to_string(kMaxDepth) + " levels");
  }
  PyObject* v = value.ptr();
  if (v == Py_None) return nullptr;
  // bool before int: Python's bool is an int.
  if (PyBool_Check(v)) return v == Py_True;
  if (PyFloat_Check(v)) return PyFloat_AS_DOUBLE(v);
  if (PyLong_Check(v)) {
    int overflow = 0;
    const long long x = PyLong_AsLongLongAndOverflow(v, &overflow);
    if (overflow == 0) return x;
    // Beyond 64 bits: the double JSON would read it as.
    const double d = PyLong_AsDouble(v);
    if (d == -1.0 && PyErr_Occurred()) throw py::error_already_set();
    return d;
  }
  if (PyUnicode_Check(v)) {
    Py_ssize_t size = 0;
    const char* text = PyUnicode_AsUTF8AndSize(v, &size);
    if (text == nullptr) throw py::error_already_set();
    return std::string(text, static_cast<size_t>(size));
  }
  if (PyDict_Check(v)) {
    nlohmann::json out = nlohmann::json::object();
    PyObject* key = nullptr;
    PyObject* item = nullptr;
    Py_ssize_t pos = 0;
    while (PyDict_Next(v, &pos, &key, &item)) {
      if (!PyUnicode_Check(key)) {
        throw py::type_error("spec key " + std::string(py::repr(key)) + " at " + path.Text() +
                             " is not a string");
      }
      Py_ssize_t size = 0;
      const char* text = PyUnicode_AsUTF8AndSize(key, &size);
      if (text == nullptr) throw py::error_already_set();
      const std::string_view name(text, static_cast<size_t>(size));
      path.tokens.push_back({name});
      out[std::string(name)] = ToJson(item, path);
      path.tokens.pop_back();
    }
    return out;
  }
  if (PyList_Check(v) || PyTuple_Check(v)) {
    nlohmann::json out = nlohmann::json::array();
    const py::sequence seq = py::reinterpret_borrow<py::sequence>(value);
    const size_t n = seq.size();
    for (size_t i = 0; i < n; ++i) {
      path.tokens.push_back({{}, static_cast<long>(i)});
      out.push_back(ToJson(seq[i], path));
      path.tokens.pop_back();
    }
    return out;
  }
  // Mappings other than dict, NumPy scalars and arrays.
  if (py::isinstance(value, py::module_::import("collections.abc").attr("Mapping"))) {
    return ToJson(py::dict(py::reinterpret_borrow<py::object>(value)), path);
  }
  if (py::hasattr(value, "tolist") && py::hasattr(value, "dtype")) {
    return ToJson(value.attr("tolist")(), path);
  }
  throw py::type_error("spec value at " + path.Text() + " is not JSON: " +
                       std::string(py::str(py::type::of(value).attr("__name__"))) +
                       " (expected dict, list, str, int, float, bool or None)");
}

nlohmann::json ToJson(const py::handle& value) {
  JsonPath path;
  return ToJson(value, path);
}

py::object ToPython(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
    case nlohmann::json::value_t::string: {
      const auto& s = j.get_ref<const std::string&>();
      return py::str(s.data(), s.size());
    }
    case nlohmann::json::value_t::array: {
      py::list out(j.size());
      for (size_t i = 0; i < j.size(); ++i) out[i] = ToPython(j[i]);
      return out;
    }
    case nlohmann::json::value_t::object: {
      py::dict out;
      for (auto it = j.begin(); it != j.end(); ++it) out[py::str(it.key())] = ToPython(it.value());
      return out;
    }
    default: return py::none();  // binary and discarded values never occur in documents
  }
}

py::dict TableToPython(const NumberTable& t) {
  py::dict out;
  for (size_t c = 0; c < t.columns.size(); ++c) {
    py::array_t<double> column(t.values.rows());
    const auto col = t.values.col(static_cast<Eigen::Index>(c));
    std::copy(col.data(), col.data() + col.size(), column.mutable_data());
    out[py::str(t.columns[c])] = std::move(column);
  }
  return out;
}

// ---- the spec argument ----------------------------------------------------------------------

// A spec as the Python functions take it: a file (read and resolved like the CLI reads its
// argument) or a document with the directory its relative files resolve against.
struct SpecInput {
  std::optional<std::string> file;
  nlohmann::json document;
  std::string base_dir;
};

SpecInput TakeSpec(const py::object& spec, const std::optional<std::string>& file,
                   const std::optional<std::string>& base_dir) {
  SpecInput in;
  if (file) {
    in.file = *file;
    in.base_dir = base_dir ? *base_dir : std::filesystem::path(*file).parent_path().string();
  } else {
    in.document = ToJson(spec);
    in.base_dir = base_dir.value_or("");
  }
  return in;
}

// Reads the file (GIL released by the caller) so that its errors are the CLI's.
const nlohmann::json& Document(SpecInput& in) {
  if (in.file) in.document = ReadJsonFile(*in.file);
  return in.document;
}

// ---- evaluations.csv and the other tables ---------------------------------------------------

enum class ColumnKind { kInteger, kNumber, kText };

// Numbers as the CSV writer wrote them (shortest round trip, "NaN"); from_chars reads them
// back to the same double.
bool ParseNumber(std::string_view s, double* x) {
  if (s.empty()) {
    *x = std::nan("");
    return true;
  }
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, *x);
  return ec == std::errc() && ptr == end;
}

bool IsInteger(std::string_view s) {
  if (s.empty() || s.size() > 18) return false;
  const size_t start = s[0] == '-' ? 1 : 0;
  return start < s.size() && s.find_first_not_of("0123456789", start) == std::string_view::npos;
}

// Column name -> NumPy array (int64 when every field is an integer, float64 when every field
// is a number or empty), or a list of str.
py::dict ReadTable(const std::string& file) {
  std::string text;
  CsvView table;
  std::vector<ColumnKind> kinds;
  std::vector<std::vector<double>> numbers;
  {
    py::gil_scoped_release release;
    text = ReadCsvText(file);
    table = ParseCsvView(text, file);
    const size_t columns = table.header.size();
    kinds.assign(columns, ColumnKind::kInteger);
    numbers.assign(columns, std::vector<double>(table.rows));
    for (size_t c = 0; c < columns; ++c) {
      bool all_empty = true;
      for (size_t r = 0; r < table.rows && kinds[c] != ColumnKind::kText; ++r) {
        const std::string_view field = table.at(r, c);
        all_empty = all_empty && field.empty();
        if (!ParseNumber(field, &numbers[c][r])) {
          kinds[c] = ColumnKind::kText;
        } else if (kinds[c] == ColumnKind::kInteger && !IsInteger(field)) {
          kinds[c] = ColumnKind::kNumber;
        }
      }
      // A column of empty fields is text (e.g. `reason` when nothing failed).
      if (all_empty && table.rows > 0) kinds[c] = ColumnKind::kText;
    }
  }
  py::dict out;
  const size_t rows = table.rows;
  for (size_t c = 0; c < table.header.size(); ++c) {
    py::str name(table.header[c].data(), table.header[c].size());
    if (kinds[c] == ColumnKind::kInteger) {
      py::array_t<std::int64_t> column(static_cast<py::ssize_t>(rows));
      auto* data = column.mutable_data();
      for (size_t r = 0; r < rows; ++r) {
        const std::string_view f = table.at(r, c);
        std::from_chars(f.data(), f.data() + f.size(), data[r]);
      }
      out[name] = std::move(column);
    } else if (kinds[c] == ColumnKind::kNumber) {
      py::array_t<double> column(static_cast<py::ssize_t>(rows));
      std::copy(numbers[c].begin(), numbers[c].end(), column.mutable_data());
      out[name] = std::move(column);
    } else {
      py::list column(rows);
      for (size_t r = 0; r < rows; ++r) {
        const std::string_view f = table.at(r, c);
        column[r] = py::str(f.data(), f.size());
      }
      out[name] = std::move(column);
    }
  }
  return out;
}

// ---- the routes -----------------------------------------------------------------------------

py::object Evaluate(const py::object& spec, const std::optional<std::string>& file,
                    const std::optional<std::string>& base_dir,
                    const std::vector<std::string>& gradient,
                    const std::vector<std::string>& gradient_of) {
  SpecInput in = TakeSpec(spec, file, base_dir);
  nlohmann::json result;
  {
    py::gil_scoped_release release;
    result = EvaluateDocument(Document(in), in.base_dir, gradient, "gradient", gradient_of, "gradient_of");
  }
  return ToPython(result);
}

py::object Simulate(const py::object& spec, const std::optional<std::string>& file,
                    const std::optional<std::string>& base_dir, bool histories) {
  SpecInput in = TakeSpec(spec, file, base_dir);
  SimulationRun run;
  std::optional<NumberTable> first_table, psd_table;
  int segment = 0;
  {
    py::gil_scoped_release release;
    const nlohmann::json& document = Document(in);
    const SimulationSpec parsed = ReadSimulationSpec(document, in.base_dir);
    run = SimulateDocument(parsed, document, histories);
    if (histories) {
      first_table = FirstRealizationTable(*run.first);
      psd_table = RoadPsdTable(parsed.design.design, parsed.monte_carlo, *run.first, &segment);
      run.first.reset();
    }
  }
  py::dict out(ToPython(run.document));
  if (histories) {
    py::dict h;
    h["first_realization"] = TableToPython(*first_table);
    h["road_psd"] = TableToPython(*psd_table);
    h["welch_segment"] = segment;
    out["histories"] = h;
  }
  return out;
}

py::object Fit(const py::object& spec, const std::optional<std::string>& file,
               const std::optional<std::string>& base_dir,
               const std::optional<std::string>& plot_dir, const std::string& plot_format) {
  SpecInput in = TakeSpec(spec, file, base_dir);
  const std::optional<FigureFormat> format = FigureFormatFromName(plot_format);
  if (!format) {
    throw py::value_error("plot_format: '" + plot_format +
                          "' is not allowed (expected \"svg\" or \"png\")");
  }
  FitRun run;
  {
    py::gil_scoped_release release;
    FitPlotOptions plots;
    plots.format = *format;
    if (plot_dir) {
      plots.draw = true;
      plots.dir = *plot_dir;
    }
    run = FitDocument(Document(in), in.base_dir, plots);
  }
  return py::make_tuple(ToPython(run.document), py::cast(run.warnings));
}

py::object RunStudyDocument(const py::object& study, const std::optional<std::string>& file,
                            const std::optional<std::string>& base_dir, const std::string& out_dir,
                            int threads, bool progress, bool plots,
                            const std::string& plot_format, bool report) {
  SpecInput in = TakeSpec(study, file, base_dir);
  const std::optional<FigureFormat> format = FigureFormatFromName(plot_format);
  if (!format) {
    throw py::value_error("plot_format: '" + plot_format +
                          "' is not allowed (expected \"png\" or \"svg\")");
  }
  RunResult result;
  {
    py::gil_scoped_release release;
    const StudySpec spec = in.file && !base_dir ? LoadStudySpec(*in.file)
                                                : ParseStudySpec(Document(in), in.base_dir);
    RunOptions options;
    options.out_dir = out_dir;
    options.plots = plots;
    options.plot_format = *format;
    options.progress = progress;
    options.threads = threads;
    options.report = report;
    result = RunStudy(spec, options);
  }
  return ToPython(result.summary);
}

// The comparison table of `specs` (documents, or None where `files` names a file or a
// study's results folder), as columns; the names are the files, or "design <i>" for a document.
py::object Compare(const py::list& specs, const std::vector<std::optional<std::string>>& files,
                   const std::optional<std::string>& base_dir) {
  std::vector<nlohmann::json> documents(files.size());
  std::vector<std::string> names;
  for (size_t i = 0; i < files.size(); ++i) {
    if (!files[i]) documents[i] = ToJson(specs[i]);
    names.push_back(files[i] ? *files[i] : "design " + std::to_string(i + 1));
  }
  CsvTable table;
  {
    py::gil_scoped_release release;
    std::vector<nlohmann::json> comparable;
    for (size_t i = 0; i < files.size(); ++i) {
      comparable.push_back(files[i] ? ComparableFile(*files[i])
                                    : ComparableDocument(documents[i], base_dir.value_or(""), names[i]));
    }
    table = ComparisonCsv(names, CompareMeasures(comparable));
  }
  py::dict columns;
  for (size_t c = 0; c < table.header.size(); ++c) {
    py::list column;
    for (const auto& row : table.rows) {
      double x = 0;
      if (c >= 3 && ParseNumber(row[c], &x)) {
        column.append(py::float_(x));
      } else {
        column.append(py::str(row[c]));
      }
    }
    columns[py::str(table.header[c])] = column;
  }
  return py::make_tuple(columns, py::cast(table.header));
}

// The Vega-Lite specs of a study folder's report (study/study_charts.h).
py::object StudyChartSpecs(const std::string& directory) {
  nlohmann::json charts = nlohmann::json::array();
  {
    py::gil_scoped_release release;
    for (auto& spec : StudyCharts(ReadStudyFolder(directory))) charts.push_back(std::move(spec));
  }
  return ToPython(charts);
}

py::object LoadSpec(const std::string& file) {
  nlohmann::json document;
  {
    py::gil_scoped_release release;
    document = LoadSpecDocument(file);
  }
  return ToPython(document);
}

py::object ReadJson(const std::string& file) {
  nlohmann::json document;
  {
    py::gil_scoped_release release;
    document = ReadJsonFile(file);
  }
  return ToPython(document);
}

}  // namespace
}  // namespace halfcar

PYBIND11_MODULE(_core, m) {
  using namespace halfcar;
  m.doc() = "halfcar's C++ library; use the functions of the halfcar package.";
  m.attr("__version__") = kVersion;

  // The exception classes live in halfcar/_errors.py; they outlive the module, so the
  // handles are never released.
  py::module_ errors = py::module_::import("halfcar._errors");
  static py::handle spec_error = py::object(errors.attr("SpecError")).release();
  static py::handle solver_error = py::object(errors.attr("SolverError")).release();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const GradientPointerError& e) {
      PyErr_SetObject(spec_error.ptr(), py::make_tuple(e.what(), e.gradient_pointer()).ptr());
    } catch (const InputError& e) {
      const py::object path = e.has_pointer() ? py::object(py::str(e.pointer())) : py::none();
      PyErr_SetObject(spec_error.ptr(), py::make_tuple(e.what(), path).ptr());
    } catch (const SolverError& e) {
      PyErr_SetObject(solver_error.ptr(), py::str(e.what()).ptr());
    }
  });

  const auto spec = py::arg("spec");
  const auto file = py::arg("file") = py::none();
  const auto base_dir = py::arg("base_dir") = py::none();
  m.def("evaluate", &Evaluate, spec, file, base_dir,
        py::arg("gradient") = std::vector<std::string>{},
        py::arg("gradient_of") = std::vector<std::string>{});
  m.def("simulate", &Simulate, spec, file, base_dir, py::arg("histories") = false);
  m.def("fit", &Fit, spec, file, base_dir, py::arg("plot_dir") = py::none(),
        py::arg("plot_format") = "svg");
  m.def("run_study", &RunStudyDocument, py::arg("study"), file, base_dir, py::arg("out_dir"),
        py::arg("threads") = 0, py::arg("progress") = true, py::arg("plots") = false,
        py::arg("plot_format") = "png", py::arg("report") = false);
  m.def("compare", &Compare, py::arg("specs"), py::arg("files"), base_dir);
  m.def("study_charts", &StudyChartSpecs, py::arg("directory"));
  m.def("load_spec", &LoadSpec, py::arg("file"));
  m.def("read_json", &ReadJson, py::arg("file"));
  m.def("read_table", &ReadTable, py::arg("file"));
  m.def("outputs", [] { return ToPython(OutputTableToJson()); });
}
