#include "mission/inproc_engine.h"
#include "run_static.h"

#include <chrono>
#include <cstdio>
#include <stdexcept>

#include "ipas/mission.h"
#include "launcher.h"
#include "mission_id.h"
#include "record/ipast_json.h"
#include "record/run_record.h"

namespace ipas::cli {

namespace {

void PrintHeader(const config::Scenario& sc, const StaticProblem& problem, const std::string& engine) {
  std::printf("ipas run %s: N_G=%d N_P=%d N_S=%d lambda_1=%g seed=%llu (engine %s)\n",
              sc.name.c_str(), problem.grid.size(), problem.basis.size(), sc.ipas.n_s,
              sc.ipas.lambda_1, static_cast<unsigned long long>(sc.seed), engine.c_str());
  std::fflush(stdout);
}

// The record and the console lines of a finished mission, the same for every engine.
// mission: the distributed mission's id (docs/PROTOCOL.md, Mission identity); empty in process.
int RecordAndPrint(const config::Scenario& sc, const StaticProblem& problem,
                   const StaticMissionResult& result, record::RunRecord& rec, const char* engine,
                   const std::string& dir, bool quiet, const std::string& mission = "") {
  const Eigen::VectorXd theta = config::TruthTheta(sc);
  rec.Event({{"event", "mission_start"}, {"scenario", sc.name}, {"seed", sc.seed}});
  for (std::size_t i = 0; i < result.ipas.iterations.size(); ++i) {
    const IterationRecord& it = result.ipas.iterations[i];
    const Score& s = result.scores[i];
    rec.Event(record::IterationEvent(it, s));
    if (!quiet) {
      std::printf("l=%2d  placed=%2zu  meas=%3d  |I|=%2zu  J_hat=%8.3f  J=%8.3f  J*=%8.3f  "
                  "Var=%10.4g  eps1=%7.4g%s\n",
                  it.l, it.sensors.size(), it.total_measurements, it.identified.size(),
                  it.estimated_cost, s.incurred_cost, s.true_optimal_cost, it.variance, it.eps1,
                  it.stop ? "  stop" : "");
    }
  }
  nlohmann::json summary = record::StaticSummary(sc, problem, theta, result);
  summary["engine"] = engine;
  if (!mission.empty()) summary["mission_id"] = mission;
  rec.Event({{"event", "mission_end"},
             {"converged", result.ipas.converged},
             {"iterations", result.ipas.iterations.size()},
             {"failure", result.ipas.failure}});
  rec.Finish(summary);
  if (!result.ipas.failure.empty()) {
    std::fprintf(stderr, "ipas: mission failed: %s\n", result.ipas.failure.c_str());
    return 3;
  }
  std::printf("%s after %zu iterations, %d measurements: J=%.3f vs J*=%.3f (%.3f%% suboptimal)\n",
              result.ipas.converged ? "converged" : "NOT converged (iteration limit)",
              result.ipas.iterations.size(), result.ipas.total_measurements,
              result.final_score.incurred_cost, result.final_score.true_optimal_cost,
              result.final_score.suboptimality_pct);
  std::printf("record: %s\n", dir.c_str());
  return result.ipas.converged ? 0 : 1;
}

}  // namespace

int RunStaticScenario(const config::Scenario& sc, const std::string& dir, bool quiet) {
  const StaticProblem problem = config::MakeProblem(sc);
  record::RunRecord rec(dir);
  rec.WriteScenario(config::ScenarioToYaml(sc));
  PrintHeader(sc, problem, "inproc");
  const StaticMissionResult result =
      mission::RunInProcess(problem, sc.ipas, config::TruthTheta(sc), sc.seed);
  return RecordAndPrint(sc, problem, result, rec, "inproc", dir, quiet);
}

int RunStaticDistributed(const config::Scenario& sc, const std::string& dir,
                         const DistOptions& options) {
  const bool quiet = options.quiet;
  if (options.realtime_factor > 0.0) {
    std::fprintf(stderr, "ipas: error: --realtime: static IPAS has no clock (lockstep only)\n");
    return 2;
  }
  const RecordHost rh = PrepareRecordHost(sc, options);
  const StaticProblem problem = config::MakeProblem(sc);
  record::RunRecord rec(dir);
  rec.WriteScenario(config::ScenarioToYaml(sc));
  PrintHeader(sc, problem,
              "dist: " + rh.plan.Describe() + " on DDS domain " + std::to_string(rh.domain) +
                  ", mission " + rh.mission);
  const LaunchResult lr = RunRecordHost(sc, rh, dir);
  if (!lr.ok()) {
    rec.MarkIncomplete("a mission process failed:\n" + lr.Failures());
    return 3;
  }
  StaticMissionResult result;
  const nlohmann::json actor_out = record::ReadJsonFile(dir + "/actor.json");
  record::StaticActorOutcomeFromJson(actor_out, &result.ipas, nullptr);
  const nlohmann::json referee = record::ReadJsonFile(dir + "/referee.json");
  if (!OutputsOfMission(rh.mission, actor_out, referee, dir)) return 3;
  record::StaticRefereeFromJson(referee, &result);
  if (result.scores.size() != result.ipas.iterations.size()) {
    std::fprintf(stderr, "ipas: the referee scored %zu plans of %zu\n", result.scores.size(),
                 result.ipas.iterations.size());
    rec.MarkIncomplete("the referee scored " + std::to_string(result.scores.size()) + " plans of " +
                       std::to_string(result.ipas.iterations.size()));
    return 3;
  }
  const int rc = RecordAndPrint(sc, problem, result, rec, "dist", dir, quiet, rh.mission);
  const int ticks = referee.value("ticks", 1);
  std::printf("distributed mission: %zu processes, %d iterations in %.2f s wall (lockstep alone "
              "%.0f us per iteration)\n",
              lr.names.size(), ticks, lr.wall_s, 1e6 * referee.value("ticks_wall_s", 0.0) / ticks);
  return rc;
}

}  // namespace ipas::cli
