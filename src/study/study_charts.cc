#include "study/study_charts.h"

#include <cmath>
#include <cstdlib>

#include "base/number_text.h"
#include "report/evaluation_report.h"

namespace halfcar {

namespace {

using nlohmann::json;

const char* const kSchema = "https://vega.github.io/schema/vega-lite/v5.json";
const char* const kNumberFormat = ".6~g";

// A CSV number as JSON: the same double, null for NaN or anything not a finite number.
json Number(const std::string& text) {
  if (text.empty()) return nullptr;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(v)) return nullptr;
  return v;
}

json Quantity(const std::string& field, const std::string& title) {
  return {{"field", field}, {"type", "quantitative"}, {"title", title}, {"format", kNumberFormat}};
}

json Axis(const std::string& field, const std::string& title, bool log = false) {
  json a = {{"field", field}, {"type", "quantitative"}, {"title", title},
            {"scale", {{"zero", false}}}};
  if (log) a["scale"]["type"] = "log";
  return a;
}

json Spec(const std::string& name, const std::string& title, const std::string& kind,
          const std::string& source) {
  return {{"$schema", kSchema},
          {"name", name},
          {"title", title},
          {"width", 860},
          {"height", 420},
          {"usermeta", {{"halfcar", {{"kind", kind}, {"source", source}, {"select", false}}}}},
          {"config", {{"font", "sans-serif"}, {"legend", {{"orient", "right"}, {"labelLimit", 260}}},
                      {"axis", {{"titleFontSize", 12}, {"labelFontSize", 11}}}}}};
}

// Wheel and drag zoom and pan both axes (a double click resets them).
json Zoom() { return {{{"name", "zoom"}, {"select", "interval"}, {"bind", "scales"}}}; }

std::string Text(const json& v, const std::string& fallback = "") {
  return v.is_string() ? v.get<std::string>() : fallback;
}

size_t Index(const std::vector<std::string>& header, const std::string& name) {
  for (size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return i;
  }
  return header.size();
}

// "<y> <what> @ <series>=<value>" or "<y> @ <series>=<value>" or "<y>": the parts.
struct ColumnName {
  std::string left, series, value;
};
ColumnName Split(const std::string& column) {
  ColumnName c;
  const size_t at = column.find(" @ ");
  c.left = column.substr(0, at);
  if (at != std::string::npos) {
    const std::string right = column.substr(at + 3);
    const size_t eq = right.rfind('=');
    c.series = right.substr(0, eq);
    if (eq != std::string::npos) c.value = right.substr(eq + 1);
  }
  return c;
}

// A figure's labels as the PNG figures take them: the study's own, or the quantity and unit
// of the pointer the label defaults to.
std::string XLabel(const json& figure, const std::string& x) {
  const std::string label = Text(figure.value("x_label", json()), x);
  return label == x ? VariableLabel(x) : label;
}
double YScale(const json& figure) {
  const json s = figure.value("y_scale", json(1.0));
  return s.is_number() ? s.get<double>() : 1.0;
}
std::string YLabel(const json& figure, const std::string& y) {
  const std::string label = Text(figure.value("y_label", json()), y);
  return label == y ? MetricLabel(y, YScale(figure)) : label;
}
std::string SeriesLabel(const json& figure, const std::string& series) {
  const std::string label = Text(figure.value("series_label", json()), series);
  return label == series ? VariableLabel(series) : label;
}

// Verification rows with the nonlinear value of `metric` and its standard error, and the
// values of `columns` (NaN-free): {column values..., mc, stderr}.
struct VerifiedPoint {
  std::vector<double> at;
  double mc = 0, se = 0;
  std::string design;
};
std::vector<VerifiedPoint> Verified(const StudyFolder& f, const std::vector<std::string>& columns,
                                    const std::string& metric) {
  std::vector<VerifiedPoint> out;
  const CsvTable* v = f.Table("verification");
  if (!v) return out;
  // The nonlinear car's value on the study's road where the file has it (halfcar writes it),
  // else the Monte Carlo value as simulated.
  size_t mc = Index(v->header, metric + " nonlinear_estimate");
  if (mc == v->header.size()) mc = Index(v->header, metric + " monte_carlo");
  const size_t se = Index(v->header, metric + " monte_carlo_stderr");
  if (mc == v->header.size() || se == v->header.size()) return out;
  std::vector<size_t> at;
  for (const auto& c : columns) {
    at.push_back(Index(v->header, c));
    if (at.back() == v->header.size()) return out;
  }
  const size_t design = Index(v->header, "design");
  for (const auto& row : v->rows) {
    VerifiedPoint p;
    bool ok = true;
    for (size_t c : at) {
      const json n = Number(row[c]);
      ok = ok && n.is_number();
      if (ok) p.at.push_back(n.get<double>());
    }
    const json m = Number(row[mc]), s = Number(row[se]);
    if (!ok || !m.is_number() || !s.is_number()) continue;
    p.mc = m.get<double>();
    p.se = s.get<double>();
    p.design = design < v->header.size() ? row[design] : "";
    out.push_back(std::move(p));
  }
  return out;
}

// The verified designs with both objectives' values: one pass over the rows, so that a row
// missing either is left out whole.
struct VerifiedPair {
  double x = 0, y = 0, x_se = 0, y_se = 0;
  std::string design;
};
std::vector<VerifiedPair> VerifiedPairs(const StudyFolder& f, const std::string& x_metric,
                                        const std::string& y_metric) {
  std::vector<VerifiedPair> out;
  const CsvTable* v = f.Table("verification");
  if (!v) return out;
  const auto value_column = [&](const std::string& metric) {
    const size_t estimate = Index(v->header, metric + " nonlinear_estimate");
    return estimate < v->header.size() ? estimate : Index(v->header, metric + " monte_carlo");
  };
  const size_t cx = value_column(x_metric), cy = value_column(y_metric);
  const size_t sx = Index(v->header, x_metric + " monte_carlo_stderr");
  const size_t sy = Index(v->header, y_metric + " monte_carlo_stderr");
  const size_t design = Index(v->header, "design");
  const size_t end = v->header.size();
  if (cx == end || cy == end || sx == end || sy == end) return out;
  for (const auto& row : v->rows) {
    const json a = Number(row[cx]), b = Number(row[cy]), c = Number(row[sx]), d = Number(row[sy]);
    if (!a.is_number() || !b.is_number() || !c.is_number() || !d.is_number()) continue;
    out.push_back({a.get<double>(), b.get<double>(), c.get<double>(), d.get<double>(),
                   design < end ? row[design] : ""});
  }
  return out;
}

json ParetoChart(const StudyFolder& f) {
  const CsvTable* front = f.Table("pareto");
  if (!front || f.objectives.size() < 2) return nullptr;
  const std::vector<std::string>& vars = f.variable_paths;
  json spec = Spec("pareto", "", "pareto", "pareto");
  spec["usermeta"]["halfcar"]["select"] = true;
  const std::string x_title = MetricLabel(f.objectives[0]), y_title = MetricLabel(f.objectives[1]);
  const bool colour = f.objectives.size() >= 3;
  json layers = json::array();

  json cloud = json::array();
  for (const auto& p : f.cloud) {
    cloud.push_back({{"evaluation", Number(p[0])}, {"x", Number(p[1])}, {"y", Number(p[2])}});
  }
  layers.push_back({{"name", "evaluations"},
                    {"data", {{"values", cloud}}},
                    {"mark", {{"type", "point"}, {"filled", true}, {"size", 14}, {"color", "#9e9e9e"},
                              {"opacity", 0.55}}},
                    {"encoding", {{"x", Axis("x", x_title)}, {"y", Axis("y", y_title)},
                                  {"tooltip", {{{"field", "evaluation"}, {"title", "evaluation"}},
                                               Quantity("x", x_title), Quantity("y", y_title)}}}}});

  // The front's designs with every column of pareto.csv, and the evaluation they are.
  json rows = json::array();
  json tooltip = json::array({{{"field", "evaluation"}, {"title", "evaluation"}}});
  for (size_t c = 0; c < front->header.size(); ++c) {
    tooltip.push_back(Quantity("c" + std::to_string(c), ColumnLabel(front->header[c])));
  }
  const size_t x_col = Index(front->header, f.objectives[0]);
  const size_t y_col = Index(front->header, f.objectives[1]);
  const size_t z_col = colour ? Index(front->header, f.objectives[2]) : front->header.size();
  if (x_col == front->header.size() || y_col == front->header.size()) return nullptr;
  auto design_rows = [&](const CsvTable& t) {
    json out = json::array();
    for (const auto& row : t.rows) {
      json r = json::object();
      std::vector<std::string> key;
      for (const auto& v : vars) {
        const size_t c = Index(t.header, v);
        key.push_back(c < row.size() ? row[c] : "");
      }
      const auto it = f.marked.find(DesignKey(key));
      r["evaluation"] = it != f.marked.end() ? Number(it->second[*f.Column("evaluation")]) : json();
      for (size_t c = 0; c < row.size(); ++c) r["c" + std::to_string(c)] = Number(row[c]);
      r["x"] = Number(row[x_col]);
      r["y"] = Number(row[y_col]);
      if (colour && z_col < row.size()) r["z"] = Number(row[z_col]);
      out.push_back(r);
    }
    return out;
  };
  rows = design_rows(*front);
  if (!colour) {
    layers.push_back({{"name", "front_line"},
                      {"data", {{"values", rows}}},
                      {"mark", {{"type", "line"}, {"color", "#1f77b4"}, {"strokeWidth", 1.5}}},
                      {"encoding", {{"x", Axis("x", x_title)}, {"y", Axis("y", y_title)},
                                    {"order", {{"field", "x"}, {"type", "quantitative"}}}}}});
  }
  layers.back()["params"] = Zoom();
  json point = {{"name", "front"},
                {"data", {{"values", rows}}},
                {"mark", {{"type", "point"}, {"filled", true}, {"size", 80}, {"cursor", "pointer"},
                          {"color", "#1f77b4"}}},
                {"encoding", {{"x", Axis("x", x_title)}, {"y", Axis("y", y_title)}, {"tooltip", tooltip}}}};
  if (colour) {
    point["encoding"]["color"] = {{"field", "z"}, {"type", "quantitative"},
                                  {"title", MetricLabel(f.objectives[2])},
                                  {"scale", {{"scheme", "viridis"}}}};
  }
  layers.push_back(point);
  if (const CsvTable* knee = f.Table("pareto_knee"); knee && !knee->rows.empty()) {
    layers.push_back({{"name", "knee"},
                      {"data", {{"values", design_rows(*knee)}}},
                      {"mark", {{"type", "point"}, {"shape", "diamond"}, {"filled", true}, {"size", 260},
                                {"color", "#d62728"}, {"cursor", "pointer"}}},
                      {"encoding", {{"x", Axis("x", x_title)}, {"y", Axis("y", y_title)}, {"tooltip", tooltip}}}});
  }
  // The verified designs: their nonlinear estimates with 2 standard errors each way.
  const auto verified = VerifiedPairs(f, f.objectives[0], f.objectives[1]);
  if (!verified.empty()) {
    json values = json::array();
    for (const VerifiedPair& p : verified) {
      values.push_back({{"design", p.design}, {"x", p.x}, {"y", p.y},
                        {"x_lo", p.x - 2 * p.x_se}, {"x_hi", p.x + 2 * p.x_se},
                        {"y_lo", p.y - 2 * p.y_se}, {"y_hi", p.y + 2 * p.y_se}});
    }
    const json tip = {{{"field", "design"}, {"title", "verified design"}},
                      Quantity("x", "nonlinear car (Monte Carlo) " + x_title),
                      Quantity("y", "nonlinear car (Monte Carlo) " + y_title)};
    layers.push_back({{"name", "verification_x_error"}, {"data", {{"values", values}}},
                      {"mark", {{"type", "rule"}, {"color", "#ff7f0e"}}},
                      {"encoding", {{"x", Axis("x_lo", x_title)}, {"x2", {{"field", "x_hi"}}},
                                    {"y", Axis("y", y_title)}}}});
    layers.push_back({{"name", "verification_y_error"}, {"data", {{"values", values}}},
                      {"mark", {{"type", "rule"}, {"color", "#ff7f0e"}}},
                      {"encoding", {{"x", Axis("x", x_title)}, {"y", Axis("y_lo", y_title)},
                                    {"y2", {{"field", "y_hi"}}}}}});
    layers.push_back({{"name", "verification"}, {"data", {{"values", values}}},
                      {"mark", {{"type", "point"}, {"shape", "square"}, {"filled", true}, {"size", 70},
                                {"color", "#ff7f0e"}}},
                      {"encoding", {{"x", Axis("x", x_title)}, {"y", Axis("y", y_title)}, {"tooltip", tip}}}});
  }
  spec["layer"] = layers;
  std::string subtitle = "grey: every evaluation";
  if (f.cloud_sampled) subtitle += " (an even sample of " + std::to_string(f.cloud.size()) + ")";
  subtitle += "; blue: non-dominated; red diamond: knee";
  if (!verified.empty()) subtitle += "; orange: the verified designs on the nonlinear car (Monte Carlo), ±2 standard errors";
  spec["title"] = {{"text", "Pareto front: " + f.summary.value("name", std::string())}, {"subtitle", subtitle}};
  return spec;
}

// A sweep figure: one series per value, points on lines, and verified points.
json SweepChart(const StudyFolder& f, const json& figure) {
  const std::string name = Text(figure.value("name", json()));
  const CsvTable* t = f.Table(name);
  if (!t || t->header.empty()) return nullptr;
  const std::string x = Text(figure.value("x", json()), t->header[0]);
  const std::string y = Text(figure.value("y", json()));
  const std::string series = Text(figure.value("series", json()));
  const std::string x_title = XLabel(figure, x), y_title = YLabel(figure, y);
  const std::string s_title = series.empty() ? "" : SeriesLabel(figure, series);
  json spec = Spec(name, Text(figure.value("title", json()), name), "sweep", name);
  json values = json::array();
  for (const auto& row : t->rows) {
    for (size_t c = 1; c < row.size(); ++c) {
      const json v = Number(row[c]);
      if (!v.is_number()) continue;
      const ColumnName col = Split(t->header[c]);
      values.push_back({{"x", Number(row[0])}, {"series", col.value.empty() ? json() : Number(col.value)},
                        {"y", v}});
    }
  }
  json colour = {{"field", "series"}, {"type", "ordinal"}, {"title", s_title},
                 {"scale", {{"scheme", "category10"}}}};
  json tooltip = {Quantity("x", x_title), Quantity("y", y_title)};
  if (!series.empty()) tooltip.push_back(Quantity("series", s_title));
  json enc = {{"x", Axis("x", x_title)}, {"y", Axis("y", y_title)}};
  if (!series.empty()) enc["color"] = colour;
  json line = {{"name", "lines"}, {"data", {{"values", values}}},
               {"mark", {{"type", "line"}, {"strokeWidth", 2}}}, {"encoding", enc}};
  json points = {{"name", "points"}, {"data", {{"values", values}}},
                 {"mark", {{"type", "point"}, {"filled", true}, {"size", 30}}}, {"encoding", enc}};
  points["encoding"]["tooltip"] = tooltip;
  points["params"] = Zoom();
  json layers = {line, points};
  std::vector<std::string> at{x};
  if (!series.empty()) at.push_back(series);
  const auto verified = Verified(f, at, y);
  if (!verified.empty()) {
    const double scale = YScale(figure);
    json v = json::array();
    for (const auto& p : verified) {
      json r = {{"x", p.at[0]}, {"y", p.mc * scale}, {"lo", (p.mc - 2 * p.se) * scale},
                {"hi", (p.mc + 2 * p.se) * scale}, {"design", p.design}};
      if (p.at.size() > 1) r["series"] = p.at[1];
      v.push_back(r);
    }
    json e = {{"x", Axis("x", x_title)}, {"y", Axis("lo", y_title)}, {"y2", {{"field", "hi"}}}};
    if (!series.empty()) e["color"] = colour;
    layers.push_back({{"name", "verification_error"}, {"data", {{"values", v}}}, {"mark", "rule"}, {"encoding", e}});
    json m = {{"x", Axis("x", x_title)}, {"y", Axis("y", y_title)},
              {"tooltip", {{{"field", "design"}, {"title", "verified design"}}, Quantity("y", "Monte Carlo " + y_title)}}};
    if (!series.empty()) m["color"] = colour;
    layers.push_back({{"name", "verification"}, {"data", {{"values", v}}},
                      {"mark", {{"type", "point"}, {"shape", "square"}, {"filled", false}, {"size", 90}}},
                      {"encoding", m}});
  }
  spec["layer"] = layers;
  return spec;
}

// A Monte Carlo figure: per series value the equivalent-linear and band-limited rms (lines),
// the simulated rms (points) and its 2 standard errors (rules).
json MonteCarloChart(const StudyFolder& f, const json& mc, const json& figure) {
  const std::string name = Text(figure.value("name", json()));
  const CsvTable* t = f.Table(name);
  if (!t || t->header.empty()) return nullptr;
  const std::string x = Text(mc.value("x", json()), t->header[0]);
  const std::string y = Text(figure.value("y", json()));
  const std::string series = Text(mc.value("series", json()));
  const std::string x_title = XLabel(figure, x), y_title = YLabel(figure, y);
  const std::string s_title = SeriesLabel(figure, series);
  json spec = Spec(name, Text(figure.value("title", json()), name), "monte_carlo", name);
  // Columns per series value: equivalent_linear, band_limited_linear, monte_carlo, stderr.
  json values = json::array();
  for (const auto& row : t->rows) {
    for (size_t c = 1; c + 3 < row.size(); c += 4) {
      const ColumnName col = Split(t->header[c]);
      const json mean = Number(row[c + 2]), se = Number(row[c + 3]);
      json r = {{"x", Number(row[0])}, {"series", Number(col.value)},
                {"equivalent_linear", Number(row[c])}, {"band_limited_linear", Number(row[c + 1])},
                {"monte_carlo", mean}, {"stderr", se}};
      if (mean.is_number() && se.is_number()) {
        r["lo"] = mean.get<double>() - 2 * se.get<double>();
        r["hi"] = mean.get<double>() + 2 * se.get<double>();
      }
      values.push_back(r);
    }
  }
  const json colour = {{"field", "series"}, {"type", "ordinal"}, {"title", s_title},
                       {"scale", {{"scheme", "category10"}}}};
  const json data = {{"values", values}};
  const json tooltip = {Quantity("x", x_title), Quantity("series", s_title),
                        Quantity("equivalent_linear", "equivalent linearization"),
                        Quantity("band_limited_linear", "band-limited linear"),
                        Quantity("monte_carlo", "Monte Carlo"), Quantity("stderr", "standard error")};
  spec["layer"] = {
      {{"name", "equivalent_linear"}, {"data", data}, {"mark", {{"type", "line"}, {"strokeWidth", 2}}},
       {"encoding", {{"x", Axis("x", x_title)}, {"y", Axis("equivalent_linear", y_title)}, {"color", colour}}}},
      {{"name", "band_limited_linear"}, {"data", data},
       {"mark", {{"type", "line"}, {"strokeWidth", 1.2}, {"strokeDash", {4, 3}}}},
       {"encoding", {{"x", Axis("x", x_title)}, {"y", Axis("band_limited_linear", y_title)}, {"color", colour}}}},
      {{"name", "monte_carlo_error"}, {"data", data}, {"mark", {{"type", "rule"}, {"strokeWidth", 1.5}}},
       {"encoding", {{"x", Axis("x", x_title)}, {"y", Axis("lo", y_title)}, {"y2", {{"field", "hi"}}},
                     {"color", colour}}}},
      {{"name", "monte_carlo"}, {"data", data},
       {"mark", {{"type", "point"}, {"filled", true}, {"size", 45}, {"shape", "circle"}}},
       {"encoding", {{"x", Axis("x", x_title)}, {"y", Axis("monte_carlo", y_title)}, {"color", colour},
                     {"tooltip", tooltip}}},
       {"params", Zoom()}}};
  spec["title"] = {{"text", Text(figure.value("title", json()), name)},
                   {"subtitle", "lines: equivalent linearization (solid), band-limited linear (dashed); "
                                "points: Monte Carlo with ±2 standard errors"}};
  return spec;
}

json PsdChart(const StudyFolder& f, const std::string& name) {
  const CsvTable* t = f.Table(name);
  if (!t || t->header.size() < 4) return nullptr;
  json spec = Spec(name, "Simulated and target PSD of the road profile (front wheel)", "psd", name);
  json values = json::array();
  for (const auto& row : t->rows) {
    values.push_back({{"x", Number(row[0])}, {"y", Number(row[2])}, {"curve", "simulated (Welch)"}});
  }
  for (const auto& row : t->rows) {
    values.push_back({{"x", Number(row[0])}, {"y", Number(row[3])}, {"curve", "target 2 c V / ω²"}});
  }
  spec["data"] = {{"values", values}};
  spec["layer"] = {{{"name", "psd"}, {"params", Zoom()},
                    {"mark", {{"type", "line"}, {"strokeWidth", 1.2}, {"clip", true}}},
                    {"encoding", {{"x", Axis("x", "frequency [Hz]", true)},
                                  {"y", Axis("y", "road displacement PSD [m²/(rad/s)], one-sided", true)},
                                  {"color", {{"field", "curve"}, {"type", "nominal"}, {"title", ""}}},
                                  {"tooltip", {Quantity("x", "frequency [Hz]"), Quantity("y", "PSD [m²/(rad/s)]")}}}}}};
  return spec;
}

json ConvergenceChart(const StudyFolder& f) {
  const CsvTable* t = f.Table("convergence");
  if (!t || t->header.size() < 2 || f.objectives.empty()) return nullptr;
  const std::string y_title = "best feasible " + MetricLabel(f.objectives[0]);
  json spec = Spec("convergence", "Convergence: " + f.summary.value("name", std::string()), "convergence",
                   "convergence");
  json values = json::array();
  for (size_t c = 1; c < t->header.size(); ++c) {
    const ColumnName col = Split(t->header[c]);
    std::string run = "best so far";
    if (const size_t eq = t->header[c].rfind('='); eq != std::string::npos && t->header.size() > 2) {
      run = VariableLabel(t->header[c].substr(0, eq)) + " = " + t->header[c].substr(eq + 1);
    }
    for (const auto& row : t->rows) {
      const json v = Number(row[c]);
      if (v.is_number()) values.push_back({{"x", Number(row[0])}, {"y", v}, {"run", run}});
    }
  }
  spec["data"] = {{"values", values}};
  json enc = {{"x", Axis("x", "evaluation")}, {"y", Axis("y", y_title)},
              {"tooltip", {Quantity("x", "evaluation"), Quantity("y", y_title), {{"field", "run"}, {"title", "run"}}}}};
  if (t->header.size() > 2) enc["color"] = {{"field", "run"}, {"type", "nominal"}, {"title", ""}, {"sort", nullptr}};
  spec["layer"] = {{{"name", "convergence"}, {"params", Zoom()}, {"mark", {{"type", "line"}, {"strokeWidth", 2}, {"interpolate", "step-after"}}},
                    {"encoding", enc}}};
  return spec;
}

std::vector<json> OptimumCharts(const StudyFolder& f) {
  std::vector<json> out;
  const CsvTable* t = f.Table("optimum");
  if (!t || f.fixed_paths.empty() || t->header.empty()) return out;
  const std::string x_title = VariableLabel(t->header[0]);
  const json variables = f.study.value("variables", json::array());
  const size_t columns = f.variable_paths.size() + f.objectives.size();
  for (size_t k = 1; k <= columns && k < t->header.size(); ++k) {
    const std::string& name = t->header[k];
    const bool variable = k <= f.variable_paths.size();
    bool log = false;
    if (variable && variables.is_array() && k - 1 < variables.size()) {
      log = variables[k - 1].value("scale", std::string()) == "log";
    }
    const std::string y_title = variable ? VariableLabel(name) : MetricLabel(name);
    std::string stem;
    for (char c : name) stem += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
    json spec = Spec("optimum" + stem, "Optimum " + y_title + " against " + x_title, "optimum", "optimum");
    spec["usermeta"]["halfcar"]["column"] = name;
    json values = json::array();
    for (const auto& row : t->rows) {
      if (Number(row[k]).is_number()) values.push_back({{"x", Number(row[0])}, {"y", Number(row[k])}});
    }
    spec["data"] = {{"values", values}};
    const json enc = {{"x", Axis("x", x_title)}, {"y", Axis("y", y_title, log)},
                      {"tooltip", {Quantity("x", x_title), Quantity("y", y_title)}}};
    spec["layer"] = {{{"name", "lines"}, {"params", Zoom()}, {"mark", {{"type", "line"}, {"strokeWidth", 2}}}, {"encoding", enc}},
                     {{"name", "points"}, {"mark", {{"type", "point"}, {"filled", true}, {"size", 50}}}, {"encoding", enc}}};
    out.push_back(spec);
  }
  return out;
}

}  // namespace

std::string ColumnLabel(const std::string& name) {
  const std::string metric = MetricLabel(name);
  return metric != name ? metric : VariableLabel(name);
}

std::vector<json> StudyCharts(const StudyFolder& f) {
  std::vector<json> charts;
  auto add = [&](json spec) {
    if (!spec.is_null()) charts.push_back(std::move(spec));
  };
  if (f.kind == "pareto") add(ParetoChart(f));
  const json figures = f.study.value("figures", json::array());
  for (const auto& figure : figures.is_array() ? figures : json::array()) add(SweepChart(f, figure));
  const json mc = f.study.value("monte_carlo", json::object());
  if (mc.is_object()) {
    const json mc_figures = mc.value("figures", json::array());
    for (const auto& figure : mc_figures.is_array() ? mc_figures : json::array()) {
      add(MonteCarloChart(f, mc, figure));
    }
    if (mc.contains("psd_figure") && mc["psd_figure"].is_string()) add(PsdChart(f, mc["psd_figure"]));
  }
  if (f.kind == "optimize") {
    add(ConvergenceChart(f));
    for (auto& spec : OptimumCharts(f)) add(std::move(spec));
  }
  return charts;
}

}  // namespace halfcar
