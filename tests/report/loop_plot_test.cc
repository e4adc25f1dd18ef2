#include "report/loop_plot.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "support/skip.h"

namespace halfcar {
namespace {

namespace fs = std::filesystem;

LoopData Tiny() {
  LoopData l;
  for (int i = 0; i < 30; ++i) {
    l.time.push_back(i * 0.1);
    l.displacement.push_back(0.01 * std::sin(i * 0.5));
    l.force.push_back(100 * std::sin(i * 0.5 + 0.3));
  }
  return l;
}

// `name` in the test's figure directory, with no file of that name yet.
std::string FreshFigurePath(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "halfcar_loop_plot_test";
  fs::create_directories(dir);
  fs::remove(dir / name);
  return (dir / name).string();
}

TEST(LoopPlot, WritesPngOrExplainsWhyNot) {
  const LoopData l = Tiny();
  const std::string png = FreshFigurePath("loop.png");
  const PlotOutcome o = WriteLoopPlot(l, l.force, png, "it's a test", FigureFormat::kPng);
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    EXPECT_FALSE(o.written);
    EXPECT_NE(o.message.find("gnuplot"), std::string::npos);
    HALFCAR_SKIP_TEST("gnuplot not installed");
  }
  ASSERT_TRUE(o.written) << o.message;
  std::ifstream in(png, std::ios::binary);
  char magic[4] = {};
  in.read(magic, 4);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  EXPECT_FALSE(fs::exists(png + ".partial.png"));
}

// The default format: a whole SVG document (its closing tag written), axes with their units,
// the title as given, both series, and no temporary file left.
TEST(LoopPlot, WritesSvgWithUnitsOnTheAxes) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) HALFCAR_SKIP_TEST("gnuplot not installed");
  const LoopData l = Tiny();
  const std::string svg = FreshFigurePath("loop.svg");
  const PlotOutcome o = WriteLoopPlot(l, l.force, svg, "loop 1: rig_a.csv", FigureFormat::kSvg);
  ASSERT_TRUE(o.written) << o.message;
  std::ifstream in(svg);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text.rfind("<?xml", 0), 0u);
  EXPECT_NE(text.find("<svg"), std::string::npos);
  // The whole document: nothing but white space after the closing tag.
  const size_t close = text.rfind("</svg>");
  ASSERT_NE(close, std::string::npos);
  EXPECT_EQ(text.find_first_not_of(" \n", close + 6), std::string::npos);
  for (const char* label : {"displacement x [mm]", "force F [N]", "loop 1: rig_a.csv", "measured",
                            "fitted"}) {
    EXPECT_NE(text.find(label), std::string::npos) << label;
  }
  EXPECT_FALSE(fs::exists(svg + ".partial.svg"));
}

TEST(LoopPlot, MissingGnuplotIsAWarningNotACrash) {
  const char* old_path = std::getenv("PATH");
  const std::string saved = old_path ? old_path : "";
  setenv("PATH", "/nonexistent", 1);
  const LoopData l = Tiny();
  const PlotOutcome o = WriteLoopPlot(l, l.force, (fs::temp_directory_path() / "never.svg").string(), "x",
                                      FigureFormat::kSvg);
  setenv("PATH", saved.c_str(), 1);
  EXPECT_FALSE(o.written);
  EXPECT_NE(o.message.find("gnuplot not found"), std::string::npos) << o.message;
}

}  // namespace
}  // namespace halfcar
