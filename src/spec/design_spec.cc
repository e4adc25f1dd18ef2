#include "spec/design_spec.h"

#include <cctype>
#include <filesystem>
#include <set>

#include "base/sha256.h"
#include "model/design_parameter.h"
#include "model/iso8608_road_class.h"

namespace halfcar {

namespace {

BoucWenParameters ReadBoucWen(ObjectReader r) {
  BoucWenParameters p;
  p.A = r.Number("A", RangeOf(DesignField::kBoucWenA));
  p.beta = r.Number("beta", RangeOf(DesignField::kBoucWenBeta));
  p.gamma = r.Number("gamma", RangeOf(DesignField::kBoucWenGamma));
  p.n = r.Number("n", RangeOf(DesignField::kBoucWenN));
  r.Finish();
  // The law saturates (bounded z) only if beta + gamma > 0; gamma < |beta| breaks the
  // Gaussian closure's physical meaning but is still a valid law, so only require
  // beta + gamma >= 0 (no unbounded softening).
  if (p.beta + p.gamma < 0) {
    Fail(r.path(), {{"beta", p.beta}, {"gamma", p.gamma}},
             "beta + gamma >= 0 (a law whose hysteretic force grows without bound)");
  }
  return p;
}

// The fit result file `from_fit` names (relative to the spec), which must exist.
std::string FitResultFile(ObjectReader& r, const std::string& base_dir) {
  const std::string name = r.String("from_fit");
  const std::string file = ResolveSpecPath(name, base_dir);
  if (name.empty() || !IsRegularFile(file)) {
    Fail(r.PathOf("from_fit"), name,
         "a fit result file (halfcar fit -o) relative to the spec; " + file + " does not exist");
  }
  return file;
}

// The spring of a fit result (`halfcar fit`): its `suspension` and `bouc_wen` blocks.
void ReadSpringFromFit(ObjectReader& r, const std::string& base_dir, AxleParameters* a) {
  const std::string file = FitResultFile(r, base_dir);
  const nlohmann::json fit = ReadJsonFile(file);
  const std::string where = file + "#";
  ObjectReader root(fit, where);
  ObjectReader suspension = root.Object("suspension");
  a->stiffness = suspension.Number("stiffness", RangeOf(DesignField::kStiffness));
  a->alpha = suspension.Number("alpha", RangeOf(DesignField::kAlpha));
  a->damping = suspension.Number("damping", RangeOf(DesignField::kDamping));
  suspension.Finish();
  a->bouc_wen = ReadBoucWen(root.Object("bouc_wen"));
}

// `fitted_from`: {"file", "sha256"}, checked for form, not read (the values are inline).
void ReadFitProvenance(ObjectReader p) {
  p.String("file");
  const std::string sha = p.String("sha256");
  if (sha.size() != 64 || sha.find_first_not_of("0123456789abcdef") != std::string::npos) {
    Fail(p.PathOf("sha256"), sha, "a SHA-256 checksum: 64 lower-case hexadecimal digits");
  }
  p.Finish();
}

// With "from_fit", stiffness, alpha, damping and bouc_wen come from the fit result; any of
// them given next to it overrides the fit's value (e.g. a different damper with the
// measured spring).
AxleParameters ReadAxle(ObjectReader r, const std::string& base_dir) {
  AxleParameters a;
  a.cg_distance = r.Number("cg_distance", RangeOf(DesignField::kCgDistance));
  a.unsprung_mass = r.Number("unsprung_mass", RangeOf(DesignField::kUnsprungMass));
  a.tyre_stiffness = r.Number("tyre_stiffness", RangeOf(DesignField::kTyreStiffness));
  const bool from_fit = r.Has("from_fit");
  if (from_fit) ReadSpringFromFit(r, base_dir, &a);
  if (r.Has("fitted_from")) {
    if (from_fit) {
      Fail(r.PathOf("fitted_from"), r.Value("fitted_from"),
           "no fitted_from beside from_fit (fitted_from records the fit a spring's values "
           "inline came from)");
    }
    ReadFitProvenance(r.Object("fitted_from"));
  }
  if (!from_fit || r.Has("damping")) a.damping = r.Number("damping", RangeOf(DesignField::kDamping));
  if (!from_fit || r.Has("stiffness")) a.stiffness = r.Number("stiffness", RangeOf(DesignField::kStiffness));
  if (!from_fit || r.Has("alpha")) a.alpha = r.Number("alpha", RangeOf(DesignField::kAlpha));
  if (!from_fit || r.Has("bouc_wen")) a.bouc_wen = ReadBoucWen(r.Object("bouc_wen"));
  if (r.Has("rattle_space")) a.rattle_space = r.Number("rattle_space", NumberRule{0.0, 10.0, true, false});
  r.Finish();
  return a;
}

// `points`: [{"name", "x"}, ...]; names are unique identifiers (they become JSON keys and
// CSV columns), "cg" is the centre of gravity's own entry, and a point lies on the body: at
// most a wheelbase beyond either axle.
std::vector<BodyPoint> ReadPoints(ObjectReader& v, const VehicleParameters& vehicle) {
  const std::string path = v.PathOf("points");
  const nlohmann::json& list = v.Value("points");
  if (!list.is_array()) Fail(path, list, "an array of {\"name\", \"x\"} objects");
  std::vector<BodyPoint> points;
  std::set<std::string> names;
  const double a = vehicle.front.cg_distance, b = vehicle.rear.cg_distance, L = a + b;
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string at = path + "/" + std::to_string(i);
    if (!list[i].is_object()) Fail(at, list[i], "an object {\"name\", \"x\"}");
    ObjectReader r(list[i], at);
    BodyPoint p;
    p.name = r.String("name");
    bool identifier = !p.name.empty() && p.name.size() <= 64;
    for (char c : p.name) {
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) identifier = false;
    }
    if (!identifier) {
      Fail(r.PathOf("name"), p.name, "a name of 1 to 64 letters, digits, '_' or '-'");
    }
    if (p.name == "cg") Fail(r.PathOf("name"), p.name, "a name other than \"cg\" (the centre of gravity's)");
    if (!names.insert(p.name).second) {
      Fail(r.PathOf("name"), p.name, "a name no other point has");
    }
    p.x = r.Number("x", NumberRule::Closed(-(b + L), a + L));
    r.Finish();
    points.push_back(std::move(p));
  }
  return points;
}

AxleWeights ReadWeights(ObjectReader r) {
  AxleWeights w;
  w.tyre_deflection = r.Number("tyre_deflection", RangeOf(DesignField::kWeightTyreDeflection));
  w.suspension_stroke = r.Number("suspension_stroke", RangeOf(DesignField::kWeightSuspensionStroke));
  w.control_force = r.Number("control_force", RangeOf(DesignField::kWeightControlForce));
  r.Finish();
  return w;
}

}  // namespace

DesignSpec ReadDesignSpec(ObjectReader& root, const std::string& base_dir) {
  DesignSpec spec;
  Design& d = spec.design;
  {
    ObjectReader v = root.Object("vehicle");
    d.vehicle.sprung_mass = v.Number("sprung_mass", RangeOf(DesignField::kSprungMass));
    d.vehicle.pitch_inertia = v.Number("pitch_inertia", RangeOf(DesignField::kPitchInertia));
    d.vehicle.front = ReadAxle(v.Object("front"), base_dir);
    d.vehicle.rear = ReadAxle(v.Object("rear"), base_dir);
    if (v.Has("points")) d.vehicle.points = ReadPoints(v, d.vehicle);
    v.Finish();
  }
  {
    ObjectReader r = root.Object("road");
    // Exactly one of roughness (c) and an ISO 8608 class.
    const bool has_class = r.Has("iso8608_class");
    if (has_class && r.Has("roughness")) {
      Fail(r.PathOf("iso8608_class"), r.Value("iso8608_class"),
           "no class beside \"roughness\": give exactly one of the two");
    }
    if (!has_class && !r.Has("roughness")) {
      throw AtPath(r.path(), "neither \"roughness\" (c [m]) nor \"iso8608_class\" (\"A\" ... "
                             "\"H\") is given: exactly one is required");
    }
    if (has_class) {
      d.road.iso8608_class =
          r.Choice("iso8608_class", {"A", "B", "C", "D", "E", "F", "G", "H"});
      d.road.roughness = *Iso8608Roughness(d.road.iso8608_class);
    } else {
      d.road.roughness = r.Number("roughness", RangeOf(DesignField::kRoughness));
    }
    d.road.speed = r.Number("speed", RangeOf(DesignField::kSpeed));
    r.Finish();
  }
  {
    ObjectReader c = root.Object("control");
    const std::string law = c.Choice("law", {"passive", "preview_lqr"});
    d.control.law = law == "passive" ? ControlLaw::kPassive : ControlLaw::kPreviewLqr;
    // Preview and weights are validated whenever present, so that switching a spec to
    // passive needs no other edit; they are required only by preview_lqr.
    d.control.preview_distance = c.NumberOr("preview_distance", 0.0, RangeOf(DesignField::kPreviewDistance));
    d.control.wheelbase_preview = c.BooleanOr("wheelbase_preview", true);
    if (d.control.law == ControlLaw::kPreviewLqr || c.Has("weights")) {
      ObjectReader w = c.Object("weights");
      d.control.front = ReadWeights(w.Object("front"));
      d.control.rear = ReadWeights(w.Object("rear"));
      if (w.Has("body")) {
        ObjectReader b = w.Object("body");
        d.control.body.heave_acceleration = b.NumberOr(
            "heave_acceleration", 0.0, RangeOf(DesignField::kWeightHeaveAcceleration));
        d.control.body.pitch_acceleration = b.NumberOr(
            "pitch_acceleration", 0.0, RangeOf(DesignField::kWeightPitchAcceleration));
        b.Finish();
      }
      w.Finish();
    }
    c.Finish();
  }
  if (root.Has("health")) {
    ObjectReader h = root.Object("health");
    spec.design.health.exposure_hours =
        h.NumberOr("exposure_hours", spec.design.health.exposure_hours, {0.0, 24.0, true, false});
    h.Finish();
  }
  if (root.Has("linearization")) {
    ObjectReader l = root.Object("linearization");
    LinearizationOptions& o = spec.linearization;
    const std::string method = l.ChoiceOr("method", "anderson", {"anderson", "newton", "damped"});
    o.method = method == "anderson" ? LinearizationOptions::Method::kAnderson
               : method == "newton" ? LinearizationOptions::Method::kNewton
                                    : LinearizationOptions::Method::kDamped;
    o.tolerance = l.NumberOr("tolerance", o.tolerance);
    o.max_iterations = l.IntegerOr("max_iterations", o.max_iterations, NumberRule::Count(1, 100000));
    o.damping = l.NumberOr("damping", o.damping);
    o.anderson_mixing = l.NumberOr("anderson_mixing", o.anderson_mixing);
    o.anderson_depth = l.IntegerOr("anderson_depth", o.anderson_depth, NumberRule::Count(1, 10));
    l.Finish();
    if (std::string why; !o.IsValid(&why)) l.Reject(why);
  }
  return spec;
}

DesignSpec ParseDesignSpec(const nlohmann::json& spec, const std::string& base_dir,
                           const std::vector<std::string>& also_allowed) {
  ObjectReader root(spec, "");
  DesignSpec d = ReadDesignSpec(root, base_dir);
  for (const auto& key : also_allowed) root.Find(key);
  root.Finish();
  return d;
}

nlohmann::json InlineFittedSprings(const nlohmann::json& spec, const std::string& base_dir) {
  nlohmann::json out = spec;
  if (!out.is_object() || !out.contains("vehicle") || !out["vehicle"].is_object()) return out;
  for (const char* axle : {"front", "rear"}) {
    nlohmann::json* a = out["vehicle"].contains(axle) ? &out["vehicle"][axle] : nullptr;
    if (!a || !a->is_object() || !a->contains("from_fit")) continue;
    ObjectReader r(*a, std::string("/vehicle/") + axle);
    const std::string file = FitResultFile(r, base_dir);
    const std::string text = ReadSpecFileText(file);
    const nlohmann::json fit = ParseJsonText(text, file);
    // The values the reader takes from the fit, as the fit wrote them.
    ObjectReader root(fit, file + "#");
    ObjectReader suspension = root.Object("suspension");
    for (const char* key : {"stiffness", "alpha", "damping"}) {
      const nlohmann::json& value = suspension.Value(key);
      if (!a->contains(key)) (*a)[key] = value;
    }
    if (!a->contains("bouc_wen")) (*a)["bouc_wen"] = root.Value("bouc_wen");
    a->erase("from_fit");
    (*a)["fitted_from"] = {
        {"file", std::filesystem::absolute(file).lexically_normal().string()},
        {"sha256", Sha256Hex(text)}};
  }
  return out;
}

}  // namespace halfcar
