// The CAREX collection (tests/support/carex.h) solved through an installed halfcar by the
// Schur route, which needs the SLICOT plugin: run without HALFCAR_PLUGIN_DIR, the library must
// find the plugin of the installation this program was built against. Prints the plugin file
// the process loaded and a line per example; exits 0 when all 15 examples are solved within
// the bounds of the CAREX test (tests/control/carex_test.cc), 1 when one is not, 4 when the
// plugin cannot be loaded.
#include <cstdio>
#include <fstream>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "base/errors.h"
#include "control/riccati.h"
#include "support/carex.h"

namespace {

// The file the process has mapped whose name ends in `name` ("" if none).
std::string MappedFile(const std::string& name) {
  std::ifstream maps("/proc/self/maps");
  for (std::string line; std::getline(maps, line);) {
    const auto path = line.find('/');
    if (path != std::string::npos && line.size() >= name.size() &&
        line.compare(line.size() - name.size(), name.size(), name) == 0) {
      return line.substr(path);
    }
  }
  return "";
}

}  // namespace

int main() {
  using namespace halfcar;
  int solved = 0, count = 0;
  for (const testing::CarexExample& e : testing::CarexDefaults()) {
    ++count;
    CareSolution s;
    try {
      s = CareBySchur(e.A, e.B, e.Q, e.R);
    } catch (const InstallationError& error) {
      std::fprintf(stderr, "%s\n", error.what());
      return 4;
    } catch (const SolverError& error) {
      std::printf("%s: declined: %s\n", e.name.c_str(), error.what());
      continue;
    }
    // Against the known solution, else the long-double one from this answer.
    double change = 0;
    const std::optional<Eigen::MatrixXd> reference =
        e.X ? e.X : testing::CarexLongDoubleSolution(e, s.S, &change);
    if (!reference) {
      std::printf("%s: no reference solution\n", e.name.c_str());
      continue;
    }
    const testing::CarexConditioning c = testing::EstimateCarexConditioning(e, *reference);
    const double residual = testing::CarexLongDoubleResidual(e, s.S);
    const double error = (s.S - *reference).norm() / reference->norm();
    const bool ok = residual <= testing::CarexResidualBound(c, true) &&
                    error <= testing::CarexErrorBound(c, residual) &&
                    change <= 0.01 * testing::CarexErrorBound(c, residual);
    std::printf("%s n=%ld m=%ld: residual %.1e, error %.1e against the %s solution%s\n",
                e.name.c_str(), static_cast<long>(e.A.rows()), static_cast<long>(e.B.cols()),
                residual, error, e.X ? "known" : "long-double", ok ? "" : ": OUT OF BOUNDS");
    if (ok) ++solved;
  }
  std::printf("plugin %s\n", MappedFile("/halfcar_slicot.so").c_str());
  std::printf("CareBySchur solved %d of %d CAREX examples\n", solved, count);
  return solved == count ? 0 : 1;
}
