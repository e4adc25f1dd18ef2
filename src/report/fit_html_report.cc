#include "report/fit_html_report.h"

#include <cmath>
#include <cstdio>
#include <map>

#include "base/atomic_file.h"
#include "base/number_text.h"
#include "base/version.h"
#include "report/html_page.h"

namespace halfcar {

namespace {

using nlohmann::json;

std::string Shown(const json& v) {
  if (!v.is_number()) return v.is_null() ? "<span class=\"nan\">—</span>" : HtmlEscape(v.dump());
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v.get<double>());
  return "<span title=\"" + FormatNumber(v.get<double>()) + "\">" + text + "</span>";
}

const std::map<std::string, std::string>& ParameterUnits() {
  static const std::map<std::string, std::string> units = {
      {"stiffness", "N/m"}, {"alpha", "-"}, {"damping", "N s/m"}, {"A", "-"}, {"beta", "m^-n"},
      {"gamma", "m^-n"},    {"n", "-"},     {"force_offset", "N"}};
  return units;
}

}  // namespace

std::vector<json> FitCharts(const std::vector<LoopData>& loops,
                            const std::vector<std::vector<double>>& model_force) {
  std::vector<json> charts;
  for (size_t l = 0; l < loops.size(); ++l) {
    const LoopData& loop = loops[l];
    const size_t n = loop.size();
    const size_t step = n > kReportLoopPoints ? (n + kReportLoopPoints - 1) / kReportLoopPoints : 1;
    json measured = json::array(), fitted = json::array();
    for (size_t i = 0; i < n; i += step) {
      measured.push_back({{"x", loop.displacement[i]}, {"force", loop.force[i]}, {"t", loop.time[i]}});
      if (l < model_force.size() && i < model_force[l].size()) {
        fitted.push_back({{"x", loop.displacement[i]}, {"force", model_force[l][i]}, {"t", loop.time[i]}});
      }
    }
    const json x = {{"field", "x"}, {"type", "quantitative"}, {"title", "displacement [m]"}};
    const json y = {{"field", "force"}, {"type", "quantitative"}, {"title", "restoring force [N]"}};
    const json tooltip = {{{"field", "t"}, {"type", "quantitative"}, {"title", "time [s]"}, {"format", ".6~g"}},
                          {{"field", "x"}, {"type", "quantitative"}, {"title", "displacement [m]"}, {"format", ".6~g"}},
                          {{"field", "force"}, {"type", "quantitative"}, {"title", "force [N]"}, {"format", ".6~g"}}};
    std::string title = "loop " + std::to_string(l + 1) + ": " + loop.source;
    if (step > 1) {
      title += " (" + std::to_string(measured.size()) + " of its " + std::to_string(n) +
               " samples, evenly spaced)";
    }
    charts.push_back({{"$schema", "https://vega.github.io/schema/vega-lite/v5.json"},
                      {"name", "loop" + std::to_string(l + 1)},
                      {"title", {{"text", title}, {"subtitle", "grey: measured; blue: fitted Bouc–Wen model"}}},
                      {"width", 560},
                      {"height", 340},
                      {"usermeta", {{"halfcar", {{"kind", "loop"}, {"source", loop.source}, {"select", false}}}}},
                      {"layer", {{{"name", "measured"}, {"data", {{"values", measured}}},
                                  {"mark", {{"type", "point"}, {"filled", true}, {"size", 10}, {"color", "#8c8c8c"}, {"opacity", 0.6}}},
                                  {"encoding", {{"x", x}, {"y", y}, {"tooltip", tooltip}}}},
                                 {{"name", "fitted"}, {"data", {{"values", fitted}}},
                                  {"mark", {{"type", "line"}, {"color", "#1f77b4"}, {"strokeWidth", 1.6}}},
                                  {"encoding", {{"x", x}, {"y", y}, {"order", {{"field", "t"}, {"type", "quantitative"}}}}}}}}});
  }
  return charts;
}

std::string FitReportHtml(const json& document, const std::vector<LoopData>& loops,
                          const std::vector<std::vector<double>>& model_force, const ChartLibrary& library) {
  HtmlPage page;
  page.title = "Bouc–Wen fit — halfcar fit report";
  std::string& h = page.body;
  h += "<nav><a href=\"#parameters\">parameters</a> <a href=\"#quality\">quality</a> <a href=\"#charts\">loops</a> "
       "<a href=\"#warnings\">warnings</a> <a href=\"#provenance\">provenance</a></nav>\n";
  h += "<header>\n<h1>Bouc–Wen fit</h1>\n<p class=\"meta\">" + std::to_string(loops.size()) + " loop(s) · halfcar " +
       HtmlEscape(document.value("version", std::string(kVersion))) + "</p>\n</header>\n";
  h += "<section id=\"parameters\">\n<h2>Parameters</h2>\n<table class=\"compare\"><thead><tr><th>parameter</th><th>unit</th>"
       "<th>value</th><th>standard error</th></tr></thead><tbody>\n";
  const json parameters = document.value("parameters", json::object());
  const json errors = document.value("std_errors", json::object());
  const json fixed = document.value("fixed", json::object());
  for (auto it = parameters.begin(); it != parameters.end(); ++it) {
    const auto unit = ParameterUnits().find(it.key());
    h += "<tr><td>" + HtmlEscape(it.key()) + (fixed.contains(it.key()) ? " (held)" : "") + "</td><td>" +
         HtmlEscape(unit != ParameterUnits().end() ? unit->second : "") + "</td><td class=\"num\">" + Shown(it.value()) +
         "</td><td class=\"num\">" + Shown(errors.value(it.key(), json())) + "</td></tr>\n";
  }
  h += "</tbody></table>\n";
  if (document.contains("gauge")) h += "<p class=\"note\">" + HtmlEscape(document["gauge"].value("note", std::string())) + "</p>\n";
  h += "</section>\n<section id=\"quality\">\n<h2>Fit quality</h2>\n<table class=\"compare\"><thead><tr><th>loop</th><th>samples</th>"
       "<th>rmse [N]</th><th>nrmse [-]</th><th>R² [-]</th><th>z(0) [m]</th></tr></thead><tbody>\n";
  const json loop_docs = document.value("loops", json::array());
  for (size_t l = 0; l < loop_docs.size(); ++l) {
    const json& d = loop_docs[l];
    h += "<tr><td>" + HtmlEscape(d.value("file", std::string())) + "</td><td class=\"num\">" + Shown(d.value("samples", json())) +
         "</td><td class=\"num\">" + Shown(d.value("rmse", json())) + "</td><td class=\"num\">" + Shown(d.value("nrmse", json())) +
         "</td><td class=\"num\">" + Shown(d.value("r2", json())) + "</td><td class=\"num\">" + Shown(d.value("initial_z", json())) +
         "</td></tr>\n";
  }
  if (document.contains("overall")) {
    const json& o = document["overall"];
    h += "<tr><td><strong>all loops</strong></td><td class=\"num\">" + Shown(o.value("samples", json())) + "</td><td class=\"num\">" +
         Shown(o.value("rmse", json())) + "</td><td class=\"num\">" + Shown(o.value("nrmse", json())) + "</td><td class=\"num\">" +
         Shown(o.value("r2", json())) + "</td><td></td></tr>\n";
  }
  h += "</tbody></table>\n";
  if (document.contains("solver")) {
    h += "<p class=\"note\">" + HtmlEscape(document["solver"].value("brief_report", std::string())) + "</p>\n";
  }
  h += "</section>\n<section id=\"charts\">\n<h2>Loops</h2>\n";
  const std::vector<json> charts = FitCharts(loops, model_force);
  for (size_t i = 0; i < charts.size(); ++i) {
    h += "<figure class=\"chart\" id=\"chart-" + std::to_string(i) + "\" data-name=\"" + HtmlEscape(charts[i].value("name", std::string())) +
         "\"><div class=\"view\"></div></figure>\n";
  }
  h += "</section>\n<section id=\"warnings\">\n<h2>Warnings</h2>\n";
  const json warnings = document.value("warnings", json::array());
  if (warnings.empty()) h += "<p>None.</p>\n";
  for (const auto& w : warnings) h += "<p class=\"warning\">" + HtmlEscape(w.is_string() ? w.get<std::string>() : w.dump()) + "</p>\n";
  h += "</section>\n<section id=\"provenance\">\n<h2>Provenance</h2>\n<p>halfcar " + HtmlEscape(document.value("version", std::string(kVersion))) +
       "; charts by";
  for (const auto& lib : library.scripts) h += " " + HtmlEscape(lib.name) + " " + HtmlEscape(lib.version);
  h += " (inlined)</p>\n<details><summary>the fit spec as given</summary><pre>" +
       HtmlEscape(document.value("spec", json::object()).dump(2, ' ', false, json::error_handler_t::replace)) +
       "</pre></details>\n</section>\n";
  json list = json::array();
  for (size_t i = 0; i < charts.size(); ++i) list.push_back({{"id", "chart-" + std::to_string(i)}, {"spec", charts[i]}});
  page.data = ScriptJson({{"charts", list}});
  return RenderHtmlPage(page, library);
}

void WriteFitReport(const std::string& file, const json& document, const std::vector<LoopData>& loops,
                    const std::vector<std::vector<double>>& model_force) {
  WriteFileAtomically(file, FitReportHtml(document, loops, model_force, LoadChartLibrary()));
}

}  // namespace halfcar
