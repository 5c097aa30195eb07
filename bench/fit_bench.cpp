// Time of each fit of the default campaign and of the whole campaign (issue 4: the campaign in
// under 60 s; issue 7 target: under 10 s).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "contactcal/fit/campaign.h"

namespace contactcal {
namespace {

const std::string kSets = std::string(CONTACTCAL_SOURCE_DIR) + "/data/sets/";

void BM_Fit(benchmark::State& state, std::string model, std::string file, std::string lambda) {
  const Table table = read_table(kSets + file);
  FitSettings settings;
  settings.lambda = lambda;
  for (auto _ : state) benchmark::DoNotOptimize(fit_model(model, {table}, settings));
}

BENCHMARK_CAPTURE(BM_Fit, coulomb, "coulomb", "sliding_untreated.csv", "r")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Fit, rolling_r, "rolling", "rolling_untreated.csv", "r")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Fit, rolling_a, "rolling", "rolling_untreated.csv", "a")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Fit, rail, "rail", "rail.csv", "r")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Fit, roughness, "roughness", "rolling_roughness.csv", "r")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Fit, hertz, "hertz", "indent_fused_quartz.csv", "r")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Fit, sinter, "sinter", "neck_radius_110C.csv", "r")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Fit, modified_frenkel, "modified_frenkel", "neck_radius_110C.csv", "r")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Fit, friction_loop_replay, "friction_loop", "friction_loop_untreated_100uN.csv", "r")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Fit, sinter_replay, "sinter_replay", "neck_radius_110C.csv", "r")
    ->Unit(benchmark::kMillisecond);

void BM_DefaultCampaign(benchmark::State& state) {
  const Campaign campaign = read_campaign(kSets + "campaign.json");
  const auto out = std::filesystem::temp_directory_path() / "contactcal_bench_results";
  for (auto _ : state) run_campaign(campaign, out, [](const std::string&) {});
  std::filesystem::remove_all(out);
}
BENCHMARK(BM_DefaultCampaign)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace contactcal
