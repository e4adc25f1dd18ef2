#include "solver/plausibility.h"

#include <cmath>
#include <cstdio>

#include "base/number_text.h"
#include "model/iso8608_road_class.h"

namespace halfcar {

namespace {

constexpr const char* kClasses[] = {"A", "B", "C", "D", "E", "F", "G", "H"};

// c of a displacement PSD Gd(n0) [m^3].
double RoughnessOf(double gd) {
  return M_PI * kIso8608ReferenceFrequency * kIso8608ReferenceFrequency * gd;
}

std::string Percent(double fraction) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g %%", 100.0 * fraction);
  return text;
}

std::string Short(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

}  // namespace

std::string PlausibilityOfValue(DesignField field, double value) {
  if (field == DesignField::kSpeed && value > plausibility::kMaxSpeed) {
    return "speed " + FormatNumber(value) + " m/s (" + Short(3.6 * value) +
           " km/h) is above " + FormatNumber(plausibility::kMaxSpeed) +
           " m/s: was it given in km/h? The spec takes m/s (" + FormatNumber(value) +
           " km/h is " + Short(value / 3.6) + " m/s)";
  }
  if (field != DesignField::kRoughness) return "";
  // The classes' band limits: a factor 2 around the geometric means 16e-6 4^k m^3.
  const double lowest = RoughnessOf(8e-6), highest = RoughnessOf(2 * 262144e-6);
  if (value > highest || value < lowest) {
    return "road roughness c = " + FormatNumber(value) + " m is " +
           (value > highest ? "beyond class H's band (c < " + Short(highest) + " m)"
                            : "below class A's band (c >= " + Short(lowest) + " m)") +
           " of ISO 8608: is it Gd(n0) [m^3], or in other units? c = pi n0^2 Gd(n0) "
           "(docs/spec.md); the outputs still name the nearest class";
  }
  for (const char* name : kClasses) {
    const double gd = *Iso8608DisplacementPsd(name);
    if (std::abs(value - gd) <= 1e-9 * gd) {
      return "road roughness c = " + FormatNumber(value) + " m is class " + name +
             "'s Gd(n0) in m^3, not its c = pi n0^2 Gd(n0) = " + Short(RoughnessOf(gd)) +
             " m: give \"iso8608_class\": \"" + name + "\" or that c";
    }
  }
  return "";
}

std::vector<std::string> InputPlausibility(const Design& design) {
  std::vector<std::string> out;
  for (const std::string& w : {PlausibilityOfValue(DesignField::kSpeed, design.road.speed),
                               design.road.iso8608_class.empty()
                                   ? PlausibilityOfValue(DesignField::kRoughness, design.road.roughness)
                                   : std::string()}) {
    if (!w.empty()) out.push_back(w);
  }
  return out;
}

std::vector<std::string> PlausibilityWarnings(const Design& design, const DesignEvaluation& e) {
  std::vector<std::string> out = InputPlausibility(design);
  const OutputLayout& layout = *e.layout;
  const auto value = [&](OutputId id, int instance) -> std::optional<double> {
    const std::optional<int> entry = layout.Find(id, instance);
    if (!entry) return std::nullopt;
    return e.value(*entry);
  };
  for (int a = 0; a < 2; ++a) {
    const std::string axle = a == 0 ? "front" : "rear";
    if (const auto s = value(OutputId::kSaturation, a); s && *s > plausibility::kMaxSaturation) {
      out.push_back(axle + " spring saturation " + Short(*s) +
                    " (its rms hysteretic displacement over the largest it can have) is above " +
                    Short(plausibility::kMaxSaturation) +
                    ": the spring rides on its hysteretic bound much of the time, where the "
                    "Gaussian closure is least accurate; check the design with halfcar simulate");
    }
    if (const auto p = value(OutputId::kExceedanceProbability, a); p && *p > plausibility::kMaxExceedance) {
      out.push_back(axle + " suspension stroke beyond its rattle space " + Percent(*p) +
                    " of the time (above " + Percent(plausibility::kMaxExceedance) +
                    "): the car would ride on its bump stops, which the model does not have");
    }
    if (const auto p = value(OutputId::kLiftOffProbability, a); p && *p > plausibility::kMaxLiftOff) {
      out.push_back(axle + " tyre off the road " + Percent(*p) + " of the time (above " +
                    Percent(plausibility::kMaxLiftOff) +
                    "): the linear tyre pulls the wheel down instead, so the responses "
                    "overstate road holding");
    }
  }
  for (int place = 0; place <= static_cast<int>(design.vehicle.points.size()); ++place) {
    if (const auto v = value(OutputId::kTotalValue, place); v && *v > plausibility::kMaxTotalValue) {
      const std::string name = layout.InstanceName(OutputScope::kPlace, place);
      out.push_back("ISO 2631-1 total value " + Short(*v) + " m/s^2 at " +
                    (name == "cg" ? std::string("the centre of gravity") : name) + " is above " +
                    Short(plausibility::kMaxTotalValue) +
                    " m/s^2, beyond any road vehicle's ride: check the road's roughness and "
                    "speed and their units");
    }
  }
  return out;
}

}  // namespace halfcar
