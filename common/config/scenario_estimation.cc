// The estimation section (the prior and the filter's update form, and for kind: ipast the
// sensor network's mode) and the ipas section (the static loop of chapter 2). Read and written.
#include "config/scenario_sections.h"
#include "estimation/network_check.h"
#include "ipas/options_check.h"

namespace ipas::config {

void ParseEstimation(Section& root, Scenario& s) {
  using N = estimation::NetworkOptionRanges;
  Section est = root.Child("estimation");
  s.ipas.lambda_0 = est.Number("lambda_0", s.ipas.lambda_0, IpasOptionRanges::lambda_0);
  s.ipas.update =
      est.Choice("update", UpdateName(s.ipas.update), {"information", "tmatrix"}) == "tmatrix"
          ? estimation::UpdateForm::kTMatrix
          : estimation::UpdateForm::kInformation;
  estimation::NetworkOptions& n = s.ipast.network;
  const std::string mode =
      est.Choice("mode", estimation::ModeName(n.mode), {"centralized", "icf", "kcf", "local"});
  n.mode = mode == "icf"     ? estimation::EstimationMode::kIcf
           : mode == "kcf"   ? estimation::EstimationMode::kKcf
           : mode == "local" ? estimation::EstimationMode::kLocal
                             : estimation::EstimationMode::kCentralized;
  n.rounds = est.Integer("rounds", n.rounds, N::rounds);
  const std::string graph =
      est.Choice("graph", estimation::GraphName(n.graph), {"complete", "ring", "disk"});
  n.graph = graph == "ring"   ? estimation::GraphKind::kRing
            : graph == "disk" ? estimation::GraphKind::kDisk
                              : estimation::GraphKind::kComplete;
  n.radius = est.Number("radius", n.radius, N::radius);
  n.kcf_gain = est.Number("kcf_gain", n.kcf_gain, N::kcf_gain);
  RequireValidSoFar(s);
  est.Finish();
}

void EmitEstimation(YAML::Emitter& e, const Scenario& s) {
  e << YAML::Key << "estimation" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "lambda_0" << YAML::Value << s.ipas.lambda_0;
  e << YAML::Key << "update" << YAML::Value << UpdateName(s.ipas.update);
  const estimation::NetworkOptions& n = s.ipast.network;
  e << YAML::Key << "mode" << YAML::Value << estimation::ModeName(n.mode);
  e << YAML::Key << "rounds" << YAML::Value << n.rounds;
  e << YAML::Key << "graph" << YAML::Value << estimation::GraphName(n.graph);
  e << YAML::Key << "radius" << YAML::Value << n.radius;
  e << YAML::Key << "kcf_gain" << YAML::Value << n.kcf_gain;
  e << YAML::EndMap;
}

void ParseStatic(Section& root, Scenario& s) {
  using R = IpasOptionRanges;
  IpasOptions& o = s.ipas;
  Section ip = root.Child("ipas");
  o.lambda_1 = ip.Number("lambda_1", o.lambda_1, R::lambda_1);
  o.lambda_2 = ip.Number("lambda_2", o.lambda_2, R::lambda_2);
  o.gamma = ip.Number("gamma", o.gamma, R::gamma);
  o.max_iterations = ip.Integer("max_iterations", o.max_iterations, R::max_iterations);
  o.replan = ip.Choice("replan", o.replan == ReplanRule::kEps2 ? "eps2" : "every",
                       {"every", "eps2"}) == "eps2"
                 ? ReplanRule::kEps2
                 : ReplanRule::kEvery;
  o.variance =
      ip.Choice("variance", o.variance == estimation::VarianceMode::kExact ? "exact" : "paper",
                {"paper", "exact"}) == "exact"
          ? estimation::VarianceMode::kExact
          : estimation::VarianceMode::kPaper;
  o.stop = ip.Choice("stop", o.stop == StopCriterion::kInformation ? "information" : "variance",
                     {"variance", "information"}) == "information"
               ? StopCriterion::kInformation
               : StopCriterion::kVariance;
  o.search = ip.Choice("planner", o.search == planning::GraphSearch::kAStar ? "astar" : "dijkstra",
                       {"dijkstra", "astar"}) == "astar"
                 ? planning::GraphSearch::kAStar
                 : planning::GraphSearch::kDijkstra;
  RequireValidSoFar(s);
  ip.Finish();
}

void EmitStatic(YAML::Emitter& e, const Scenario& s) {
  const IpasOptions& o = s.ipas;
  e << YAML::Key << "ipas" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "lambda_1" << YAML::Value << o.lambda_1;
  e << YAML::Key << "lambda_2" << YAML::Value << o.lambda_2;
  e << YAML::Key << "gamma" << YAML::Value << o.gamma;
  e << YAML::Key << "max_iterations" << YAML::Value << o.max_iterations;
  e << YAML::Key << "replan" << YAML::Value << (o.replan == ReplanRule::kEps2 ? "eps2" : "every");
  e << YAML::Key << "variance" << YAML::Value
    << (o.variance == estimation::VarianceMode::kExact ? "exact" : "paper");
  e << YAML::Key << "stop" << YAML::Value
    << (o.stop == StopCriterion::kInformation ? "information" : "variance");
  e << YAML::Key << "planner" << YAML::Value
    << (o.search == planning::GraphSearch::kAStar ? "astar" : "dijkstra");
  e << YAML::EndMap;
}

const char* UpdateName(estimation::UpdateForm u) {
  return u == estimation::UpdateForm::kInformation ? "information" : "tmatrix";
}

}  // namespace ipas::config
