#include "report/loop_plot.h"

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "report/plots.h"

namespace halfcar {

namespace fs = std::filesystem;

PlotOutcome WriteLoopPlot(const LoopData& loop, const std::vector<double>& model_force,
                          const std::string& file, const std::string& title,
                          FigureFormat format) {
  if (!GnuplotAvailable()) return {false, "gnuplot not found on PATH; no plot " + file};
  static std::atomic<int> counter{0};  // plots may be drawn side by side
  const fs::path temp_dir = fs::temp_directory_path();
  const std::string tag = "halfcar_fit_" + std::to_string(getpid()) + "_" + std::to_string(counter++);
  const fs::path data = temp_dir / (tag + ".dat");
  const fs::path script = temp_dir / (tag + ".gp");
  const std::string partial = file + ".partial." + FileExtension(format);
  {
    std::ofstream out(data);
    out.precision(10);
    for (size_t i = 0; i < loop.size(); ++i) {
      out << loop.displacement[i] * 1e3 << ' ' << loop.force[i] << ' ' << model_force[i] << '\n';
    }
  }
  {
    std::ofstream out(script);
    out << GnuplotTerminalLine(format) << "\n"
        << "set output " << GnuplotQuote(partial) << "\n"
        << "set title " << GnuplotQuote(title) << " noenhanced\n"
        << "set xlabel 'displacement x [mm]'\nset ylabel 'force F [N]'\nset grid\n"
        << "set key outside below center horizontal height 1\n"
        << "plot " << GnuplotQuote(data.string())
        << " using 1:2 with points pt 7 ps 0.3 lc rgb '#909090' title 'measured', \\\n"
        << "     '' using 1:3 with lines lw 2 lc rgb " << GnuplotQuote(PlotColour(0))
        << " title 'fitted'\n";
  }
  const PlotOutcome outcome = RunGnuplot(script.string(), "", partial, file);
  std::error_code ec;
  fs::remove(data, ec);
  fs::remove(script, ec);
  if (outcome.written) RemoveOtherFormat(file, format);
  return outcome;
}

}  // namespace halfcar
