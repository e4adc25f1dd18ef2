#include "fitting/loop_plot.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace halfcar::fitting {

namespace {

namespace fs = std::filesystem;

bool GnuplotAvailable() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

// pngcairo draws anti-aliased lines; the libgd png terminal is the fallback.
const char* PngTerminal() {
  static const bool cairo =
      std::system("gnuplot -e 'set terminal pngcairo' >/dev/null 2>&1") == 0;
  return cairo ? "pngcairo size 900,650" : "png size 900,650";
}

std::string QuoteForGnuplot(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

}  // namespace

PlotOutcome WriteLoopPlot(const LoopData& loop, const std::vector<double>& model_force,
                          const std::string& png_file, const std::string& title) {
  if (!GnuplotAvailable()) return {false, "gnuplot not found on PATH; no plot " + png_file};
  static int counter = 0;
  const fs::path temp_dir = fs::temp_directory_path();
  const std::string tag = "halfcar_fit_" + std::to_string(getpid()) + "_" + std::to_string(counter++);
  const fs::path data = temp_dir / (tag + ".dat");
  const fs::path script = temp_dir / (tag + ".gp");
  const std::string partial = png_file + ".partial.png";
  {
    std::ofstream out(data);
    out.precision(10);
    for (size_t i = 0; i < loop.size(); ++i) {
      out << loop.displacement[i] * 1e3 << ' ' << loop.force[i] << ' ' << model_force[i] << '\n';
    }
  }
  {
    std::ofstream out(script);
    out << "set terminal " << PngTerminal() << "\n"
        << "set output " << QuoteForGnuplot(partial) << "\n"
        << "set title " << QuoteForGnuplot(title) << " noenhanced\n"
        << "set xlabel 'displacement x [mm]'\nset ylabel 'force F [N]'\nset grid\n"
        << "set key top left\n"
        << "plot " << QuoteForGnuplot(data.string())
        << " using 1:2 with points pt 7 ps 0.3 lc rgb '#7f7f7f' title 'measured', \\\n"
        << "     '' using 1:3 with lines lw 2 lc rgb '#d62728' title 'fitted'\n";
  }
  const std::string command = "gnuplot " + QuoteForGnuplot(script.string()) + " 2>/dev/null";
  const int status = std::system(command.c_str());
  std::error_code ec;
  fs::remove(data, ec);
  fs::remove(script, ec);
  if (status != 0 || !fs::exists(partial)) {
    fs::remove(partial, ec);
    return {false, "gnuplot failed (status " + std::to_string(status) + "); no plot " + png_file};
  }
  fs::rename(partial, png_file, ec);
  if (ec) {
    fs::remove(partial, ec);
    return {false, "cannot move plot into place: " + png_file};
  }
  return {true, ""};
}

}  // namespace halfcar::fitting
