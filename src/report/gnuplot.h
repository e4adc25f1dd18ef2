#pragma once
// Running gnuplot for the figures of fits and studies. A missing or failing gnuplot is
// reported in the outcome, never thrown: the CSV or fit result it illustrates stands.
#include <optional>
#include <string>

namespace halfcar {

struct PlotOutcome {
  bool written = false;
  std::string message;  // why not, when not written
};

// The file format of a figure. PNG is a raster image; SVG is vector graphics, which keeps
// thousands of measured points sharp when zoomed and which gnuplot writes about 3x faster
// (no rasterizing or zlib compression of a 900 x 650 image).
enum class FigureFormat { kPng, kSvg };
const char* FileExtension(FigureFormat format);  // "png", "svg"
std::optional<FigureFormat> FigureFormatFromName(const std::string& name);  // "png", "svg"

// After `file` was drawn in `format`: removes the figure of the same name in the other format
// (from an earlier run), which no kept script draws any more and which would show results
// older than the CSV beside it.
void RemoveOtherFormat(const std::string& file, FigureFormat format);

// Whether `gnuplot` is on PATH (checked on every call, in this process: PATH may change).
bool GnuplotAvailable();
// The script line that selects the PNG terminal: pngcairo (anti-aliased) where this gnuplot
// has it, else the libgd "png" terminal. Decided by gnuplot itself when it runs the script,
// so no gnuplot process is started only to ask (such a probe would cost 0.1 s of a `halfcar fit`).
const char* GnuplotPngTerminalLine();
// The script line that selects `format`'s terminal at the figures' size (900 x 650).
const char* GnuplotTerminalLine(FigureFormat format);
// 'text' for a gnuplot string literal, and for a POSIX shell word.
std::string GnuplotQuote(const std::string& text);
std::string ShellQuote(const std::string& text);

// Runs gnuplot on `script_file` from `working_dir`; the script must draw into `partial_file`,
// which is renamed to `file` on success so that no half-written figure ever has the final name.
PlotOutcome RunGnuplot(const std::string& script_file, const std::string& working_dir,
                       const std::string& partial_file, const std::string& file);

}  // namespace halfcar
