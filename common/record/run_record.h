// The run record: runs/<id>/ with the resolved scenario, events.jsonl (one JSON
// object per line) and summary.json. Keys of machine-dependent values contain "wall" or "host",
// so two records of the same seeded run compare equal field by field once those are dropped.
#pragma once

#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "config/scenario.h"
#include "ipas/ipast.h"
#include "ipas/mission.h"

namespace ipas::record {

class RunRecord {
 public:
  // Creates dir (and parents). Throws std::runtime_error if it cannot be written.
  explicit RunRecord(const std::string& dir);
  const std::string& dir() const { return dir_; }
  void WriteScenario(const std::string& yaml);
  void Event(const nlohmann::json& e);
  void WriteSummary(const nlohmann::json& s);

 private:
  std::string dir_;
  std::ofstream events_;
};

nlohmann::json IterationEvent(const IterationRecord& rec, const Score& score);
nlohmann::json StaticSummary(const config::Scenario& sc, const StaticProblem& problem,
                             const Eigen::VectorXd& theta_true, const StaticMissionResult& r);

// A run id that sorts by time: <name>-<UTC yyyymmddThhmmss>-s<seed>.
std::string MakeRunId(const std::string& name, std::uint64_t seed);

}  // namespace ipas::record

namespace ipas::record {

// IPAST records: one event per plan start, plan result, reconfiguration and the mission end,
// in tick order; the per-tick variance timeline as CSV; and the summary.
std::vector<nlohmann::json> IpastEvents(const IpastMissionResult& r, const IpastOptions& o);
void WriteIpastTimeline(const std::string& file, const IpastMissionResult& r, double dt_kf);
nlohmann::json IpastSummary(const config::Scenario& sc, const StaticProblem& problem,
                            const IpastMissionResult& r);

}  // namespace ipas::record
