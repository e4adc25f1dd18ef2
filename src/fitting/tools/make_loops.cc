// halfcar_make_loops: writes one synthetic test-rig loop (CSV: t, x, F) from stated Bouc–Wen
// spring parameters, with seeded measurement noise. scripts/make_fit_data.sh makes the
// example data in data/fit/ with it.
#include <cstdio>
#include <iostream>

#include <CLI/CLI.hpp>

#include "base/atomic_file.h"
#include "base/errors.h"
#include "fitting/synthetic_loops.h"

int main(int argc, char** argv) {
  using namespace halfcar;
  CLI::App app{"Synthetic force-displacement loop of a Bouc-Wen spring (CSV on -o)"};
  SharedVector p{};
  p[fit_parameter::kStiffness] = 20000; p[fit_parameter::kAlpha] = 0.5; p[fit_parameter::kDamping] = 0; p[fit_parameter::kA] = 1; p[fit_parameter::kBeta] = 50;
  p[fit_parameter::kGamma] = 50; p[fit_parameter::kN] = 1; p[fit_parameter::kForceOffset] = 0;
  SyntheticLoopSpec spec;
  std::string output;
  app.add_option("--stiffness", p[fit_parameter::kStiffness], "k [N/m]")->capture_default_str();
  app.add_option("--alpha", p[fit_parameter::kAlpha], "alpha [-]")->capture_default_str();
  app.add_option("--damping", p[fit_parameter::kDamping], "c [N s/m]")->capture_default_str();
  app.add_option("--A", p[fit_parameter::kA], "A [-]")->capture_default_str();
  app.add_option("--beta", p[fit_parameter::kBeta], "beta [m^-n]")->capture_default_str();
  app.add_option("--gamma", p[fit_parameter::kGamma], "gamma [m^-n]")->capture_default_str();
  app.add_option("--n", p[fit_parameter::kN], "n [-]")->capture_default_str();
  app.add_option("--force-offset", p[fit_parameter::kForceOffset], "F0 [N]")->capture_default_str();
  app.add_option("--amplitude", spec.amplitude, "X [m]")->capture_default_str();
  app.add_option("--frequency", spec.frequency, "f [Hz]")->capture_default_str();
  app.add_option("--cycles", spec.cycles, "record length in periods")->capture_default_str();
  app.add_option("--samples", spec.samples, "number of samples")->capture_default_str()
      ->check(CLI::Range(2, 10000000));
  app.add_option("--force-noise", spec.force_noise, "noise std / force range")->capture_default_str();
  app.add_option("--seed", spec.seed, "noise seed")->capture_default_str();
  app.add_option("-o,--output", output, "CSV file to write")->required();
  CLI11_PARSE(app, argc, argv);

  const LoopData loop = SimulateLoop(p, spec);
  std::string text = "t,x,F\n";
  char line[128];
  for (size_t i = 0; i < loop.size(); ++i) {
    std::snprintf(line, sizeof line, "%.9g,%.9g,%.9g\n", loop.time[i], loop.displacement[i], loop.force[i]);
    text += line;
  }
  try {
    halfcar::WriteFileAtomically(output, text);
  } catch (const halfcar::InputError& e) {
    std::cerr << "halfcar_make_loops: error: " << e.what() << "\n";
    return halfcar::kExitInputError;
  }
  return 0;
}
