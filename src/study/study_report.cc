#include "study/study_report.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>

#include "base/atomic_file.h"
#include "base/number_text.h"
#include "base/version.h"
#include "report/evaluation_report.h"
#include "report/html_page.h"
#include "study/study_charts.h"

namespace halfcar {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

std::string Esc(std::string_view text) { return HtmlEscape(text); }

// A number for a person: 6 significant digits, the exact value (as the CSV files write it)
// in its title.
std::string Shown(double v) {
  if (!std::isfinite(v)) return "<span class=\"nan\">" + FormatNumber(v) + "</span>";
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return "<span title=\"" + FormatNumber(v) + "\">" + text + "</span>";
}
std::string Shown(const json& v) {
  if (v.is_number()) return Shown(v.get<double>());
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_string()) return Esc(v.get<std::string>());
  if (v.is_null()) return "<span class=\"nan\">—</span>";
  return Esc(v.dump());
}
double ToDouble(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && !text.empty() ? v : std::nan("");
}

std::string Change(double base, double value) {
  if (!std::isfinite(base) || !std::isfinite(value) || base == 0) return "<td class=\"num\">—</td>";
  const double percent = 100 * (value - base) / std::abs(base);
  char text[32];
  std::snprintf(text, sizeof text, "%+.2f %%", percent);
  const char* cls = std::abs(percent) < 0.005 ? "num" : percent < 0 ? "num down" : "num up";
  return std::string("<td class=\"") + cls + "\">" + text + "</td>";
}

// The JSON text of a CSV cell: the number as written when it is a JSON number, null for NaN,
// else a string.
bool IsJsonNumber(const std::string& s) {
  size_t i = 0;
  const size_t n = s.size();
  if (i < n && s[i] == '-') ++i;
  if (i == n) return false;
  if (s[i] == '0') {
    ++i;
  } else if (s[i] >= '1' && s[i] <= '9') {
    while (i < n && std::isdigit(static_cast<unsigned char>(s[i]))) ++i;
  } else {
    return false;
  }
  if (i < n && s[i] == '.') {
    ++i;
    if (i == n || !std::isdigit(static_cast<unsigned char>(s[i]))) return false;
    while (i < n && std::isdigit(static_cast<unsigned char>(s[i]))) ++i;
  }
  if (i < n && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
    if (i == n || !std::isdigit(static_cast<unsigned char>(s[i]))) return false;
    while (i < n && std::isdigit(static_cast<unsigned char>(s[i]))) ++i;
  }
  return i == n;
}
void AppendCell(std::string& out, const std::string& cell, bool numeric) {
  if (numeric && IsJsonNumber(cell)) {
    out += cell;
  } else if (numeric && cell == "NaN") {
    out += "null";
  } else {
    out += json(cell).dump(-1, ' ', false, json::error_handler_t::replace);
  }
}

std::string Section(const std::string& id, const std::string& title) {
  return "<section id=\"" + id + "\">\n<h2>" + Esc(title) + "</h2>\n";
}

std::string Text(const json& v, const char* key, const std::string& fallback = "") {
  return v.is_object() && v.contains(key) && v[key].is_string() ? v[key].get<std::string>() : fallback;
}

// ---- what the study is ----------------------------------------------------------------

std::string Overview(const StudyFolder& f) {
  const json& s = f.summary;
  const json& study = f.study;
  std::string h = "<header>\n<h1>" + Esc(s.value("name", std::string("study"))) + "</h1>\n";
  const json document = s.value("study", json::object());
  if (const std::string d = Text(document, "description"); !d.empty()) h += "<p class=\"description\">" + Esc(d) + "</p>\n";
  h += "<p class=\"meta\">" + Esc(f.kind) + " study · " + std::to_string(f.evaluations) + " evaluations, " +
       std::to_string(f.failed) + " failed · halfcar " + Esc(s.value("version", std::string("?"))) + "</p>\n</header>\n";

  h += Section("study", "What varied, and how it searched");
  h += "<table class=\"plain\" id=\"variables\">\n<thead><tr><th>variable</th><th>JSON Pointer</th><th>values</th></tr></thead>\n<tbody>\n";
  const json variables = study.value("variables", json::array());
  for (const auto& v : variables.is_array() ? variables : json::array()) {
    const std::string path = Text(v, "path");
    std::string range;
    if (v.contains("values") && v["values"].is_array() && !v["values"].empty()) {
      double lo = INFINITY, hi = -INFINITY;
      for (const auto& x : v["values"]) {
        if (x.is_number()) {
          lo = std::min(lo, x.get<double>());
          hi = std::max(hi, x.get<double>());
        }
      }
      range = std::to_string(v["values"].size()) + " values from " + Shown(lo) + " to " + Shown(hi);
    } else {
      range = "between " + Shown(v.value("lower", json())) + " and " + Shown(v.value("upper", json()));
      range += Text(v, "scale") == "log" ? " (log scale)" : "";
      if (v.contains("initial")) range += ", from " + Shown(v["initial"]);
    }
    // A scheduled variable: one value per scenario, or per value of a design field.
    if (v.contains("per_scenario") && v["per_scenario"].is_string()) {
      const std::string by = v["per_scenario"].get<std::string>();
      range += "; one value per " + Esc(by.substr(by.rfind('/') + 1)) + " (<code>" + Esc(by) + "</code>)";
    } else if (v.contains("per_scenario") && v["per_scenario"] == true) {
      range += "; one value per scenario";
    }
    h += "<tr><td>" + Esc(VariableLabel(path)) + "</td><td><code>" + Esc(path) + "</code></td><td>" + range + "</td></tr>\n";
  }
  if (!f.fixed_paths.empty()) {
    const json each = study["for_each"];
    std::string values;
    for (const auto& x : each.value("values", json::array())) values += (values.empty() ? "" : ", ") + Shown(x);
    h += "<tr><td>" + Esc(VariableLabel(f.fixed_paths[0])) + " (one optimization per value)</td><td><code>" +
         Esc(f.fixed_paths[0]) + "</code></td><td>" + values + "</td></tr>\n";
  }
  h += "</tbody>\n</table>\n<ul class=\"search\">\n";
  // With scenarios: over what each objective and constraint holds.
  const json scenario_list = study.value("scenarios", json::array());
  const size_t scenario_count = scenario_list.is_array() ? scenario_list.size() : 0;
  const auto over = [&](const json& entry, const char* fallback) {
    if (scenario_count == 0 || Text(entry, "metric").rfind("/scenarios/", 0) == 0) return std::string();
    const std::string how = Text(entry, "over", fallback);
    if (how == "each" || how == "max") {
      return std::string(entry.contains("min") || std::string(fallback) == "each" ? ", in each of the " : ", the worst of the ") +
             std::to_string(scenario_count) + " scenarios";
    }
    return ", " + Esc(how) + " over the " + std::to_string(scenario_count) + " scenarios";
  };
  const json objectives = study.value("objectives", json::array());
  for (const auto& o : objectives.is_array() ? objectives : json::array()) {
    h += "<li>objective: " + std::string(Text(o, "sense", "min") == "max" ? "maximize " : "minimize ") +
         Esc(MetricLabel(Text(o, "metric"))) + over(o, "max") + " <code>" + Esc(Text(o, "metric")) + "</code></li>\n";
  }
  const json constraints = study.value("constraints", json::array());
  for (const auto& c : constraints.is_array() ? constraints : json::array()) {
    std::string bound;
    if (c.contains("min")) bound += " ≥ " + Shown(c["min"]);
    if (c.contains("max")) bound += std::string(bound.empty() ? "" : " and") + " ≤ " + Shown(c["max"]);
    h += "<li>constraint: " + Esc(MetricLabel(Text(c, "metric"))) + bound + over(c, "each") + " <code>" +
         Esc(Text(c, "metric")) + "</code></li>\n";
  }
  auto optimizer = [&](const json& o) {
    if (!o.is_object()) return std::string();
    std::string t = Esc(Text(o, "library"));
    if (const std::string a = Text(o, "algorithm"); !a.empty() && a != Text(o, "library")) t += " " + Esc(a);
    if (const std::string g = Text(o, "gradient"); !g.empty()) t += ", gradient: " + Esc(g);
    return t;
  };
  if (f.kind == "sweep" && s.contains("sweep")) {
    h += "<li>search: " + Esc(Text(s["sweep"], "mode", "grid")) + " sweep of " + Shown(s["sweep"].value("points", json())) +
         " designs</li>\n";
  } else if (f.kind == "optimize" && s.contains("optimizer")) {
    h += "<li>search: " + optimizer(s["optimizer"]) + ", at most " + Shown(s["optimizer"].value("max_evaluations", json())) +
         " evaluations, " + Shown(s["optimizer"].value("starts", json())) + " start(s)</li>\n";
    if (s.contains("result")) {
      h += "<li>result: " + Esc(Text(s["result"], "termination")) + " — " + Esc(Text(s["result"], "message")) + "</li>\n";
    }
  } else if (f.kind == "pareto" && s.contains("pareto")) {
    const json& p = s["pareto"];
    h += "<li>search: " + Esc(Text(p, "method")) + (p.contains("optimizer") ? " with " + optimizer(p["optimizer"]) : "") +
         ", " + Shown(p.value("points_requested", json())) + " points requested</li>\n";
    h += "<li>result: " + Esc(Text(p, "message")) + "</li>\n";
  }
  h += "</ul>\n</section>\n";
  return h;
}

// ---- the best designs against the base --------------------------------------------------

struct Chosen {
  std::string title;
  json values;              // {path: value}
  json metrics;             // {metric: value} of the summary (objectives, constraints)
  json fixed;               // for_each value or null
  std::string termination;  // optimize
};

std::vector<Chosen> ChosenDesigns(const StudyFolder& f) {
  std::vector<Chosen> out;
  const json& s = f.summary;
  auto take = [&](const json& best, const std::string& title, json fixed, std::string termination) {
    if (!best.is_object() || !best.contains("values")) return;
    out.push_back({title, best["values"], best.value("metrics", json::object()), std::move(fixed), std::move(termination)});
  };
  if (s.contains("best")) take(s["best"], "Best design of the sweep", nullptr, "");
  // A corrected study (study.verify.correct) chooses the corrected optima; the linear ones
  // stay beside them.
  const json correction = s.value("correction", json::object());
  const json corrected = correction.is_object() ? correction.value("runs", json::array()) : json::array();
  // The correction's run of this label ("optimum", "<path> = <value>").
  const auto take_corrected = [&](const std::string& label, const std::string& at, json fixed) {
    if (!corrected.is_array()) return;
    const auto it = std::find_if(corrected.begin(), corrected.end(),
                                 [&](const json& r) { return r.is_object() && r.value("run", std::string()) == label; });
    if (it == corrected.end()) return;
    const json& run = *it;
    const json iterations = run.value("iterations", json::array());
    const int chosen = run.value("chosen_iteration", 0);
    if (!iterations.is_array() || chosen < 0 || static_cast<size_t>(chosen) >= iterations.size()) return;
    json best = run.value("optimum", json::object());
    best["metrics"] = iterations[static_cast<size_t>(chosen)].value("equivalent_linear", json::object());
    take(best, "Corrected optimum" + at + " (equivalent-linear values here, the simulated ones under Verification)",
         std::move(fixed), Text(run, "message"));
  };
  const bool is_corrected = corrected.is_array() && !corrected.empty();
  if (s.contains("result") && s["result"].contains("best")) {
    take_corrected("optimum", "", nullptr);
    take(s["result"]["best"], is_corrected ? "Linear optimum" : "Optimum", nullptr, Text(s["result"], "termination"));
  }
  if (s.contains("runs") && s["runs"].is_array()) {
    for (const auto& run : s["runs"]) {
      if (!run.contains("best") || !run.contains("for_each")) continue;
      const json value = run["for_each"].value("value", json());
      const std::string at = " at " + VariableLabel(Text(run["for_each"], "path")) + " = " +
                             FormatNumber(value.is_number() ? value.get<double>() : NAN);
      take_corrected(Text(run["for_each"], "path") + " = " + FormatNumber(value.is_number() ? value.get<double>() : NAN),
                     at, value);
      take(run["best"], (is_corrected ? "Linear optimum" : "Optimum") + at, value, Text(run, "termination"));
    }
  }
  if (s.contains("pareto") && s["pareto"].contains("knee")) {
    take_corrected("knee", " of the knee", nullptr);
    take(s["pareto"]["knee"], is_corrected ? "Linear knee of the Pareto front" : "Knee of the Pareto front", nullptr, "");
  }
  return out;
}

// The base design (summary.json "base") at the same for_each value.
json BaseFor(const StudyFolder& f, const json& fixed) {
  const json base = f.summary.value("base", json::object());
  const json designs = base.is_object() ? base.value("designs", json::array()) : json::array();
  for (const auto& d : designs.is_array() ? designs : json::array()) {
    if (fixed.is_null()) return d;
    const json at = d.value("fixed", json::object());
    if (!f.fixed_paths.empty() && at.contains(f.fixed_paths[0]) && at[f.fixed_paths[0]] == fixed) return d;
  }
  return nullptr;
}

std::string BestDesigns(const StudyFolder& f) {
  const std::vector<Chosen> chosen = ChosenDesigns(f);
  std::string h = Section("best", chosen.size() > 1 ? "Optima against the base design" : "The chosen design against the base design");
  if (chosen.empty()) {
    h += "<p>This study chooses no design (a sweep without objectives): its figures and table below show every design.</p>\n</section>\n";
    return h;
  }
  const json base_block = f.summary.value("base", json::object());
  h += "<p class=\"note\">Base design: " +
       Esc(base_block.is_object() && base_block.contains("description") ? base_block["description"].get<std::string>()
                                                                      : std::string("not recorded (summary.json of an earlier version)")) +
       ". Change in percent of the base value.</p>\n";
  const size_t eval_col = *f.Column("evaluation");
  for (size_t k = 0; k < chosen.size(); ++k) {
    const Chosen& c = chosen[k];
    const json base = BaseFor(f, c.fixed);
    const json base_values = base.is_object() ? base.value("values", json::object()) : json::object();
    const json base_metrics = base.is_object() ? base.value("metrics", json::object()) : json::object();
    // Its row of evaluations.csv, for every metric.
    std::vector<std::string> key;
    if (!c.fixed.is_null()) key.push_back(FormatNumber(c.fixed.get<double>()));
    for (const auto& p : f.variable_paths) {
      key.push_back(c.values.contains(p) && c.values[p].is_number() ? FormatNumber(c.values[p].get<double>()) : "NaN");
    }
    const auto row = f.marked.find(DesignKey(key));
    h += std::string("<details class=\"design\"") + (k == 0 || chosen.size() <= 2 ? " open" : "") + "><summary>" + Esc(c.title);
    if (row != f.marked.end()) {
      h += " — evaluation <a href=\"#evaluations\" class=\"goto\" data-evaluation=\"" + Esc(row->second[eval_col]) + "\">" +
           Esc(row->second[eval_col]) + "</a>";
    }
    if (!c.termination.empty()) h += " (" + Esc(c.termination) + ")";
    h += "</summary>\n<table class=\"compare\">\n<thead><tr><th>quantity</th><th>base</th><th>chosen</th><th>change</th></tr></thead>\n<tbody>\n";
    for (const auto& p : f.variable_paths) {
      const json b = base_values.value(p, json()), v = c.values.value(p, json());
      h += "<tr class=\"variable\"><td>" + Esc(VariableLabel(p)) + " <code>" + Esc(p) + "</code></td><td class=\"num\">" + Shown(b) +
           "</td><td class=\"num\">" + Shown(v) + "</td>" +
           Change(b.is_number() ? b.get<double>() : NAN, v.is_number() ? v.get<double>() : NAN) + "</tr>\n";
    }
    std::set<std::string> shown;
    auto metric_row = [&](const std::string& m, double value, const char* cls) {
      const json b = base_metrics.value(m, json());
      h += std::string("<tr class=\"") + cls + "\"><td>" + Esc(MetricLabel(m)) + " <code>" + Esc(m) + "</code></td><td class=\"num\">" +
           Shown(b) + "</td><td class=\"num\">" + Shown(value) + "</td>" + Change(b.is_number() ? b.get<double>() : NAN, value) + "</tr>\n";
    };
    for (auto it = c.metrics.begin(); it != c.metrics.end(); ++it) {
      metric_row(it.key(), it.value().is_number() ? it.value().get<double>() : NAN, "metric");
      shown.insert(it.key());
    }
    h += "</tbody>\n";
    if (row != f.marked.end()) {
      h += "<tbody class=\"more\">\n";
      const size_t first = 1 + f.fixed_paths.size() + f.variable_paths.size();
      for (size_t i = first; i < f.header.size(); ++i) {
        const std::string& m = f.header[i];
        if (m == "status" || m == "reason" || m == "wall_time" || m == "source" || shown.count(m)) continue;
        metric_row(m, ToDouble(row->second[i]), "output");
      }
      h += "</tbody>\n";
    }
    h += "</table>\n";
    if (row != f.marked.end()) h += "<button type=\"button\" class=\"toggle-more\">every output</button>\n";
    h += "</details>\n";
  }
  h += "</section>\n";
  return h;
}

// ---- charts, table, the rest -------------------------------------------------------------

std::string Charts(const std::vector<json>& charts) {
  if (charts.empty()) return "";
  std::string h = Section("charts", "Charts");
  h += "<p class=\"note\">Hover a point for its values; click a point of the front to select its evaluation in the table.</p>\n";
  for (size_t i = 0; i < charts.size(); ++i) {
    h += "<figure class=\"chart\" id=\"chart-" + std::to_string(i) + "\" data-name=\"" + Esc(charts[i].value("name", std::string())) +
         "\"><div class=\"view\"></div></figure>\n";
  }
  h += "</section>\n";
  return h;
}

std::string TableData(const StudyFolder& f) {
  std::set<std::string> key{"evaluation", "status", "reason", "wall_time", "source"};
  for (const auto& p : f.fixed_paths) key.insert(p);
  for (const auto& p : f.variable_paths) key.insert(p);
  for (const auto& p : f.objectives) key.insert(p);
  for (const auto& p : f.constraints) key.insert(p);
  const json figures = f.study.value("figures", json::array());
  for (const auto& fig : figures.is_array() ? figures : json::array()) key.insert(Text(fig, "y"));
  const std::set<std::string> text_columns{"status", "reason", "source"};
  std::string out = "{\"columns\":[";
  std::vector<bool> numeric;
  for (size_t i = 0; i < f.header.size(); ++i) {
    const std::string& c = f.header[i];
    const bool text = text_columns.count(c) > 0;
    numeric.push_back(!text);
    std::string label = c == "wall_time" ? "wall time [s]" : text || c == "evaluation" ? c : ColumnLabel(c);
    json column = {{"name", c}, {"label", label}, {"numeric", !text}, {"key", key.count(c) > 0}};
    out += (i ? "," : "") + column.dump(-1, ' ', false, json::error_handler_t::replace);
  }
  out += "],\"rows\":[";
  for (size_t r = 0; r < f.table_rows.size(); ++r) {
    out += r ? ",[" : "[";
    const auto& row = f.table_rows[r];
    for (size_t i = 0; i < row.size(); ++i) {
      if (i) out += ',';
      AppendCell(out, row[i], numeric[i]);
    }
    out += ']';
  }
  out += "],\"total\":" + std::to_string(f.evaluations) + ",\"failed\":" + std::to_string(f.failed) +
         ",\"sampled\":" + (f.sampled ? "true" : "false") + "}";
  return out;
}

std::string EvaluationsSection(const StudyFolder& f) {
  std::string h = Section("evaluations", "Evaluations");
  h += "<p class=\"note\" id=\"table-note\">" + std::to_string(f.evaluations) + " evaluations (evaluations.csv), " +
       std::to_string(f.failed) + " failed.";
  if (f.sampled) {
    h += " <strong>Sampled:</strong> the whole table would exceed " + std::to_string(kReportTableBytes / 1000000) +
         " MB, so this one holds " + std::to_string(f.table_rows.size()) + " of the " + std::to_string(f.evaluations) +
         " rows: every failed one, the designs this report marks and an even sample of the others. "
         "evaluations.csv beside this file has them all.";
  }
  h += " Click a heading to sort; pages of 100 rows.</p>\n"
       "<div class=\"controls\"><label>status <select id=\"status-filter\"><option value=\"\">all</option>"
       "<option value=\"ok\">ok</option><option value=\"failed\">failed</option></select></label> "
       "<label>filter <input id=\"text-filter\" type=\"search\" placeholder=\"text in any shown column\"></label> "
       "<label><input id=\"all-columns\" type=\"checkbox\"> every output column</label> "
       "<span id=\"table-count\"></span> <button type=\"button\" id=\"page-prev\">‹ previous</button>"
       "<button type=\"button\" id=\"page-next\">next ›</button></div>\n"
       "<div class=\"table-wrap\"><table id=\"evaluations-table\" class=\"data\"><thead></thead><tbody></tbody></table></div>\n"
       "<noscript><p>The table needs JavaScript; evaluations.csv holds the same rows.</p></noscript>\n</section>\n";
  return h;
}

std::string Warnings(const StudyFolder& f) {
  const json w = f.summary.value("warnings", json::array());
  std::string h = Section("warnings", "Warnings");
  if (!w.is_array() || w.empty()) return h + "<p>None.</p>\n</section>\n";
  h += "<ul class=\"warnings\">\n";
  for (const auto& line : w) h += "<li>" + Esc(line.is_string() ? line.get<std::string>() : line.dump()) + "</li>\n";
  return h + "</ul>\n</section>\n";
}

std::string Verification(const StudyFolder& f) {
  const CsvTable* t = f.Table("verification");
  const json block = f.summary.value("verification", json());
  if (!t && block.is_null()) return "";
  std::string h = Section("verification", "Verification by Monte Carlo");
  if (block.is_object() && block.contains("designs_verified")) {
    // The counts in one sentence, then what was not judged and why.
    const auto count = [&](const char* key) { return block.value(key, json()).is_number() ? block[key].dump() : "?"; };
    h += "<p class=\"verification-counts\">" + count("designs_verified") + " designs simulated: " +
         count("agreed") + " agree, " + count("disagreed") + " disagree, " + count("failed") + " failed (" +
         Esc(block.value("rule", std::string())) + ").</p>\n";
    const json unjudged = block.value("not_judged", json::object());
    if (unjudged.is_object() && !unjudged.empty()) {
      h += "<p>Not judged: ";
      bool first = true;
      for (const auto& [metric, why] : unjudged.items()) {
        h += std::string(first ? "" : "; ") + "<code>" + Esc(metric) + "</code>";
        if (first && why.is_string()) h += " (" + Esc(why.get<std::string>()) + ")";
        first = false;
      }
      h += ".</p>\n";
    }
  }
  if (t) {
    h += "<div class=\"table-wrap\"><table class=\"data\" id=\"verification-table\"><thead><tr>";
    for (const auto& c : t->header) {
      std::string metric = c, what;
      for (const char* suffix : {" equivalent_linear", " band_limited_linear", " monte_carlo_stderr", " monte_carlo", " nonlinear_estimate", " deviation", " bias", " agrees"}) {
        const std::string s = suffix;
        if (c.size() > s.size() && c.compare(c.size() - s.size(), s.size(), s) == 0) {
          metric = c.substr(0, c.size() - s.size());
          what = s.substr(1);
          break;
        }
      }
      h += "<th title=\"" + Esc(c) + "\">" + Esc(ColumnLabel(metric)) + (what.empty() ? "" : "<br><small>" + Esc(what) + "</small>") + "</th>";
    }
    h += "</tr></thead><tbody>\n";
    for (const auto& row : t->rows) {
      h += "<tr>";
      for (const auto& cell : row) {
        const double v = ToDouble(cell);
        h += std::isfinite(v) ? "<td class=\"num\">" + Shown(v) + "</td>" : "<td>" + Esc(cell) + "</td>";
      }
      h += "</tr>\n";
    }
    h += "</tbody></table></div>\n";
  }
  if (!block.is_null()) h += "<details><summary>summary.json verification</summary><pre>" + Esc(block.dump(2)) + "</pre></details>\n";
  return h + "</section>\n";
}

std::string Provenance(const StudyFolder& f, const ChartLibrary& library) {
  const json& s = f.summary;
  std::string h = Section("provenance", "Provenance");
  h += "<table class=\"plain\" id=\"provenance-table\"><tbody>\n";
  h += "<tr><th>program</th><td>halfcar " + Esc(s.value("version", std::string("?"))) + "</td></tr>\n";
  h += "<tr><th>wall time</th><td>" + Shown(s.value("wall_time", json())) + " s</td></tr>\n";
  if (s.contains("parallel")) {
    h += "<tr><th>parallel</th><td>" + Shown(s["parallel"].value("ranks", json())) + " rank(s) × " +
         Shown(s["parallel"].value("threads_per_rank", json())) + " thread(s) per rank</td></tr>\n";
  }
  if (s.contains("evaluations") && s["evaluations"].is_object()) {
    const json& e = s["evaluations"];
    h += "<tr><th>evaluations</th><td>" + Shown(e.value("requested", json())) + " requested: " +
         Shown(e.value("computed", json())) + " computed, " + Shown(e.value("from_store", json())) + " from the store, " +
         Shown(e.value("repeated", json())) + " repeated, " + Shown(e.value("failed", json())) + " failed";
    if (e.contains("store")) {
      h += "; store " + Esc(Text(e["store"], "file")) + ": " + Shown(e["store"].value("records_before", json())) +
           " records before, " + Shown(e["store"].value("records_after", json())) + " after";
    }
    h += "</td></tr>\n";
  }
  h += "<tr><th>report</th><td>written by halfcar " + Esc(kVersion) + " from the files of this folder; charts by";
  for (const auto& lib : library.scripts) h += " " + Esc(lib.name) + " " + Esc(lib.version);
  h += " (inlined)</td></tr>\n</tbody></table>\n";
  h += "<details><summary>the study as given</summary><pre id=\"study-document\">" +
       Esc(s.value("study", json::object()).dump(2, ' ', false, json::error_handler_t::replace)) + "</pre></details>\n";
  return h + "</section>\n";
}

std::string Navigation(bool charts, bool verification) {
  std::string h = "<nav><a href=\"#study\">study</a> <a href=\"#best\">design</a>";
  if (charts) h += " <a href=\"#charts\">charts</a>";
  h += " <a href=\"#evaluations\">evaluations</a> <a href=\"#warnings\">warnings</a>";
  if (verification) h += " <a href=\"#verification\">verification</a>";
  return h + " <a href=\"#provenance\">provenance</a></nav>\n";
}

}  // namespace

std::string StudyReportHtml(const StudyFolder& f, const ChartLibrary& library) {
  const std::vector<json> charts = StudyCharts(f);
  HtmlPage page;
  page.title = f.summary.value("name", std::string("study")) + " — halfcar study report";
  const std::string verification = Verification(f);
  page.body = Navigation(!charts.empty(), !verification.empty()) + Overview(f) + BestDesigns(f) + Charts(charts) +
              EvaluationsSection(f) + Warnings(f) + verification + Provenance(f, library);
  std::string data = "{\"charts\":";
  json list = json::array();
  for (size_t i = 0; i < charts.size(); ++i) list.push_back({{"id", "chart-" + std::to_string(i)}, {"spec", charts[i]}});
  data += list.dump(-1, ' ', false, json::error_handler_t::replace);
  data += ",\"table\":";
  data += TableData(f);
  data += "}";
  page.data = ScriptSafe(data);
  return RenderHtmlPage(page, library);
}

fs::path WriteStudyReport(const fs::path& dir) {
  const ChartLibrary library = LoadChartLibrary();
  const StudyFolder folder = ReadStudyFolder(dir);
  const fs::path file = dir / "report.html";
  WriteFileAtomically(file.string(), StudyReportHtml(folder, library));
  return file;
}

}  // namespace halfcar
