// Google Benchmarks of the static core: one IPAS run of the illustrative scenario, Dijkstra and
// A* on 400 vertices, and the baselines' geometry-only orders. Run: build/release/tools/bench/
// ipas_bench_static (figures in docs/RESULTS.md).
#include <benchmark/benchmark.h>

#include "mission/inproc_engine.h"
#include "config/scenario.h"
#include "ipas/baselines.h"
#include "ipas/mission.h"

namespace {

void BM_IpasIllustrative(benchmark::State& state) {
  const ipas::config::Scenario sc = ipas::config::DefaultScenario();
  const ipas::StaticProblem problem = ipas::config::MakeProblem(sc);
  const Eigen::VectorXd theta = ipas::config::TruthTheta(sc);
  int iters = 0;
  for (auto _ : state) {
    auto r = ipas::mission::RunInProcess(problem, sc.ipas, theta, sc.seed);
    iters = static_cast<int>(r.ipas.iterations.size());
    benchmark::DoNotOptimize(r);
  }
  state.counters["ipas_iterations"] = iters;
}
BENCHMARK(BM_IpasIllustrative)->Unit(benchmark::kMillisecond);

void BM_ProblemSetup(benchmark::State& state) {
  const ipas::config::Scenario sc = ipas::config::DefaultScenario();
  for (auto _ : state) benchmark::DoNotOptimize(ipas::config::MakeProblem(sc));
}
BENCHMARK(BM_ProblemSetup)->Unit(benchmark::kMillisecond);

void BM_ShortestPath(benchmark::State& state) {
  const ipas::config::Scenario sc = ipas::config::DefaultScenario();
  const ipas::StaticProblem problem = ipas::config::MakeProblem(sc);
  const Eigen::VectorXd c = problem.FieldOnGrid(ipas::config::TruthTheta(sc));
  const auto search = state.range(0) ? ipas::planning::GraphSearch::kAStar
                                     : ipas::planning::GraphSearch::kDijkstra;
  for (auto _ : state)
    benchmark::DoNotOptimize(
        ipas::planning::ShortestPath(problem.grid, c, problem.start, problem.goal, search));
}
BENCHMARK(BM_ShortestPath)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_BaselineOrders(benchmark::State& state) {
  ipas::field::BasisOptions bo;
  bo.n_p = static_cast<int>(state.range(0));
  ipas::field::Grid grid(20);
  ipas::field::BasisSet basis(bo, -1, 1);
  const Eigen::MatrixXd h = basis.DesignMatrix(grid);
  for (auto _ : state) {
    benchmark::DoNotOptimize(ipas::baselines::FramePotentialRemovalOrder(h));
    benchmark::DoNotOptimize(ipas::baselines::GreedyMmseOrder(h, 0.1, 1000.0, 400));
  }
}
BENCHMARK(BM_BaselineOrders)->Arg(36)->Arg(81)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
