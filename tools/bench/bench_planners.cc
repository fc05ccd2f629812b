// Google Benchmarks of the chapter 3 core on one Sec. 6.2.1 field (40 x 40 grid, 196 layers):
// sampling the moving-peaks threat table, and each time-expanded planner with and without
// waiting. Run: build/release/tools/bench/ipas_bench_planners (`ipas bench planners` gives the
// distribution over many fields).
#include <benchmark/benchmark.h>

#include <cmath>

#include "field/moving_peaks.h"
#include "planning/time_expanded.h"

namespace {

using ipas::planning::TimedPlanner;

struct StudyField {
  ipas::field::Grid grid{40, -10.0, 10.0};
  int n_layers = static_cast<int>(std::floor(100.0 / grid.delta() + 1e-9)) + 1;
  ipas::field::MovingPeaksField field =
      ipas::field::MovingPeaksField::RandomReleasedStudy(20, -10.0, 10.0, 100.0, 7);
  Eigen::MatrixXd threat;
  ipas::planning::TimeExpandedProblem problem;

  StudyField() {
    threat = field.Sample(grid, 0.0, grid.delta(), n_layers);
    ipas::field::RescaleTo(threat, 0.05, 1.0);
    problem.grid = &grid;
    problem.threat = &threat;
    problem.start = 0;
    problem.goal = grid.size() - 1;
    problem.alpha_m = 0.5;
    problem.wait.alpha_w = 0.05;
  }
};

const StudyField& Field() {
  static const StudyField f;
  return f;
}

void BM_SampleThreat(benchmark::State& state) {
  const StudyField& f = Field();
  for (auto _ : state) {
    Eigen::MatrixXd c = f.field.Sample(f.grid, 0.0, f.grid.delta(), f.n_layers);
    ipas::field::RescaleTo(c, 0.05, 1.0);
    benchmark::DoNotOptimize(c.data());
  }
}
BENCHMARK(BM_SampleThreat)->Unit(benchmark::kMillisecond);

// range(0): planner, range(1): 1 with waiting, 0 no-wait.
void BM_PlanTimeExpanded(benchmark::State& state) {
  ipas::planning::TimeExpandedProblem p = Field().problem;
  p.allow_wait = state.range(1) != 0;
  const auto planner = static_cast<TimedPlanner>(state.range(0));
  long expanded = 0;
  for (auto _ : state) {
    const auto r = ipas::planning::PlanTimeExpanded(p, planner);
    expanded = r.expanded;
    benchmark::DoNotOptimize(r.cost);
  }
  state.counters["expanded"] = static_cast<double>(expanded);
}
BENCHMARK(BM_PlanTimeExpanded)
    ->ArgNames({"planner", "wait"})
    ->Args({static_cast<int>(TimedPlanner::kDynamicProgramme), 1})
    ->Args({static_cast<int>(TimedPlanner::kAStar), 1})
    ->Args({static_cast<int>(TimedPlanner::kAStarEuclidean), 1})
    ->Args({static_cast<int>(TimedPlanner::kPrunedLoose), 1})
    ->Args({static_cast<int>(TimedPlanner::kPrunedStrict), 1})
    ->Args({static_cast<int>(TimedPlanner::kDynamicProgramme), 0})
    ->Args({static_cast<int>(TimedPlanner::kAStar), 0})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
