// The reliability campaign (docs/method.md §11): solves the equivalent-linear fixed point of
// N random designs (tests/support/design_campaign.h) and prints a Markdown table of how many
// converged, why the others did not, the iteration counts and the time per design.
//   design_campaign [N = 5000] [failures.csv]
// The optional CSV has a row per design: converged, the solver's stage, iterations, time and,
// for the others, the reason and message.
#include "support/design_campaign.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "base/errors.h"
#include "solver/statistical_linearization.h"

int main(int argc, char** argv) {
  using namespace halfcar;
  const int count = argc > 1 ? std::atoi(argv[1]) : 5000;
  LinearizationOptions options;
  if (argc > 3) {
    const std::string m = argv[3];
    options.method = m == "newton"   ? LinearizationOptions::Method::kNewton
                     : m == "damped" ? LinearizationOptions::Method::kDamped
                                     : LinearizationOptions::Method::kAnderson;
  }
  if (argc > 4) options.max_iterations = std::atoi(argv[4]);
  if (argc > 5) options.damping = std::atof(argv[5]);
  const int first = argc > 6 ? std::atoi(argv[6]) : 0;
  const std::uint64_t seed = argc > 7 ? std::strtoull(argv[7], nullptr, 10) : testing::kCampaignSeed;
  std::ofstream failures;
  if (argc > 2) failures.open(argv[2]);
  if (failures) failures << "index,converged,stage,iterations,milliseconds,initial_saturation,saturation,reason,message\n";
  int converged = 0, worst = 0;
  long iterations = 0;
  double worst_ms = 0, total_ms = 0, worst_saturation = 0;
  std::map<std::string, int> reasons;
  std::vector<int> histogram(6, 0);  // iterations <= 5, 10, 20, 50, 100, more
  for (int i = first; i < first + count; ++i) {
    const Design d = testing::CampaignDesign(seed, i);
    const auto t0 = std::chrono::steady_clock::now();
    std::string reason, message, stage;
    int its = 0;
    double sat = 0, final_sat = 0;
    try {
      const EquivalentLinearSolution s = SolveEquivalentLinearization(d, options);
      stage = ToString(s.stage);
      its = s.iterations;
      sat = s.initial_saturation;
      final_sat = std::max(s.front_saturation, s.rear_saturation);
      worst_saturation = std::max(worst_saturation, final_sat);
      ++converged;
      iterations += s.iterations;
      worst = std::max(worst, s.iterations);
      const int bins[] = {5, 10, 20, 50, 100};
      int b = 0;
      while (b < 5 && s.iterations > bins[b]) ++b;
      ++histogram[b];
    } catch (const SolverError& e) {
      reason = ToString(e.reason());
      message = e.what();
    } catch (const std::exception& e) {
      reason = "other exception";
      message = e.what();
    }
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    total_ms += ms;
    worst_ms = std::max(worst_ms, ms);
    if (!reason.empty()) ++reasons[reason];
    if (failures) {
      std::replace(message.begin(), message.end(), '"', '\'');
      failures << i << "," << (reason.empty() ? 1 : 0) << "," << stage << "," << its << ","
               << ms << "," << sat << "," << final_sat << "," << reason << ",\"" << message << "\"\n";
    }
    if ((i + 1) % 500 == 0) std::fprintf(stderr, "%d/%d designs\n", i + 1, count);
  }
  std::printf("| Designs | Converged | Share | Mean iterations | Worst iterations | Mean time | Worst time |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  std::printf("| %d | %d | %.2f %% | %.1f | %d | %.2f ms | %.1f ms |\n\n", count, converged,
              100.0 * converged / count, converged ? double(iterations) / converged : 0.0, worst,
              total_ms / count, worst_ms);
  std::printf("| Iterations | <= 5 | 6-10 | 11-20 | 21-50 | 51-100 | > 100 |\n|---|---|---|---|---|---|---|\n|"
              " designs |");
  for (int h : histogram) std::printf(" %d |", h);
  std::printf("\n\nLargest sigma_z / z_u at a solution: %.3f\n", worst_saturation);
  std::printf("\n| Not converged: reason | Designs |\n|---|---|\n");
  for (const auto& [r, n] : reasons) std::printf("| %s | %d |\n", r.c_str(), n);
  return 0;
}
