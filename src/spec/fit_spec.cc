#include "spec/fit_spec.h"

#include <filesystem>

#include "spec/json_reader.h"

namespace halfcar {

namespace {


std::string NameList(bool with_initial_z) {
  std::string list;
  for (int p = 0; p < fit_parameter::kNumShared; ++p) list += (p ? ", " : "") + std::string("\"") + ParamName(p) + "\"";
  if (with_initial_z) list += ", \"initial_z\"";
  return list;
}

int RequireName(const std::string& key, const std::string& path, bool with_initial_z) {
  const int p = ParamIndex(key);
  if (p < 0 && !(with_initial_z && key == "initial_z")) {
    Fail(path, key, "a parameter name: one of " + NameList(with_initial_z));
  }
  return p;
}

}  // namespace

FitSpec ParseFitSpec(const nlohmann::json& json, const std::string& base_dir) {
  FitSpec spec;
  FitOptions& o = spec.options;
  ObjectReader root(json, "");

  const nlohmann::json& loops = root.Value("loops");
  if (!loops.is_array() || loops.empty()) {
    Fail("/loops", loops, "a non-empty array of loop objects");
  }
  for (size_t i = 0; i < loops.size(); ++i) {
    ObjectReader r(loops[i], "/loops/" + std::to_string(i));
    LoopSource source;
    source.file = r.String("file");
    if (source.file.empty()) Fail(r.PathOf("file"), source.file, "a CSV file name");
    source.path = ResolveSpecPath(source.file, base_dir);
    if (source.path != source.file) {
      source.path = std::filesystem::path(source.path).lexically_normal().string();
    }
    source.columns.time = r.StringOr("time", source.columns.time);
    source.columns.displacement = r.StringOr("displacement", source.columns.displacement);
    source.columns.force = r.StringOr("force", source.columns.force);
    r.Finish();
    spec.loops.push_back(source);
  }

  if (root.Has("fixed")) {
    ObjectReader r = root.Object("fixed");
    for (const auto& [key, value] : json.at("fixed").items()) {
      const int p = RequireName(key, r.PathOf(key), true);
      if (p < 0) o.fixed_initial_z = r.Number(key, NumberRule::Any());
      else o.fixed[p] = r.Number(key, NumberRule::Any());
    }
    r.Finish();
  }

  if (root.Has("bounds")) {
    ObjectReader r = root.Object("bounds");
    for (const auto& [key, value] : json.at("bounds").items()) {
      const int p = RequireName(key, r.PathOf(key), false);
      const std::string path = r.PathOf(key);
      r.Value(key);
      if (!value.is_array() || value.size() != 2) Fail(path, value, "[lower, upper]");
      if (o.fixed[p]) Fail(path, value, "no bounds on a parameter that \"fixed\" holds");
      o.lower[p] = CheckNumber(value[0], path + "/0", NumberRule::Any());
      o.upper[p] = CheckNumber(value[1], path + "/1", NumberRule::Any());
    }
    r.Finish();
  }

  if (root.Has("initial")) {
    ObjectReader r = root.Object("initial");
    for (const auto& [key, value] : json.at("initial").items()) {
      const int p = RequireName(key, r.PathOf(key), false);
      if (o.fixed[p]) Fail(r.PathOf(key), value, "no guess for a parameter that \"fixed\" holds");
      o.initial[p] = r.Number(key, NumberRule::Any());
    }
    r.Finish();
  }

  if (root.Has("loss")) {
    ObjectReader r = root.Object("loss");
    const std::string type = r.Choice("type", {"none", "huber", "soft_l1", "cauchy"});
    o.loss = type == "huber" ? LossKind::kHuber
             : type == "soft_l1" ? LossKind::kSoftL1
             : type == "cauchy" ? LossKind::kCauchy
                                : LossKind::kNone;
    if (o.loss != LossKind::kNone) o.loss_scale = r.Number("scale", NumberRule::Any());
    r.Finish();
  }
  o.starts = root.IntegerOr("starts", o.starts);
  o.max_iterations = root.IntegerOr("max_iterations", o.max_iterations);
  root.Finish();
  if (std::string why; !o.IsValid(&why)) root.Reject(why);
  return spec;
}

std::vector<LoopData> ReadLoops(const FitSpec& spec) {
  std::vector<LoopData> loops;
  for (size_t i = 0; i < spec.loops.size(); ++i) {
    const LoopSource& source = spec.loops[i];
    if (!IsRegularFile(source.path)) {
      Fail("/loops/" + std::to_string(i) + "/file", source.file,
               "an existing CSV file relative to the spec; " + source.path + " does not exist");
    }
    loops.push_back(ReadLoopCsv(source.path, source.columns));
  }
  return loops;
}

}  // namespace halfcar
