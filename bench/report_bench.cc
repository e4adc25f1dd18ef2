// Writing report.html (`halfcar run` does it after every study; `halfcar report DIR` again):
// reading the folder, the charts, the page with the charting library inlined, the atomic
// write. One benchmark per shipped study (target: 0.3 s each) and a folder of 10,000
// evaluations (the iso study's rows repeated: the table sampled within its budget).
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <benchmark/benchmark.h>

#include "study/study_report.h"

namespace {

namespace fs = std::filesystem;
using namespace halfcar;

fs::path Copy(const std::string& study, const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("halfcar_report_bench_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const auto& e : fs::directory_iterator(fs::path(HALFCAR_SOURCE_DIR) / "results" / study)) {
    if (e.path().filename() != "report.html") fs::copy_file(e.path(), dir / e.path().filename());
  }
  return dir;
}

void BM_WriteStudyReport(benchmark::State& state, const std::string& study) {
  const fs::path dir = Copy(study, study);
  for (auto _ : state) WriteStudyReport(dir);
  state.counters["bytes"] = static_cast<double>(fs::file_size(dir / "report.html"));
  fs::remove_all(dir);
}

void BM_WriteStudyReport10000(benchmark::State& state) {
  const fs::path dir = Copy("iso_comfort_vs_road_holding", "ten_thousand");
  std::ifstream in(dir / "evaluations.csv");
  std::string header, line;
  std::getline(in, header);
  std::vector<std::string> rows;
  while (std::getline(in, line)) rows.push_back(line.substr(line.find(',')));
  in.close();
  std::ofstream out(dir / "evaluations.csv");
  out << header << "\n";
  for (size_t i = 0; i < 10000; ++i) out << i << rows[i % rows.size()] << "\n";
  out.close();
  for (auto _ : state) WriteStudyReport(dir);
  state.counters["bytes"] = static_cast<double>(fs::file_size(dir / "report.html"));
  fs::remove_all(dir);
}

}  // namespace

BENCHMARK_CAPTURE(BM_WriteStudyReport, seed_paper, "seed_paper")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_WriteStudyReport, comfort_vs_road_holding, "comfort_vs_road_holding")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_WriteStudyReport, iso_comfort_vs_road_holding, "iso_comfort_vs_road_holding")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_WriteStudyReport, preview_per_speed, "preview_per_speed")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_WriteStudyReport, driver_comfort_iso_weighted, "driver_comfort_iso_weighted")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_WriteStudyReport, driver_comfort_unweighted, "driver_comfort_unweighted")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WriteStudyReport10000)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
