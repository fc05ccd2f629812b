// The scenario loader's entry points: the built-in default, reading a file or a text (each
// section by its reader, scenario_sections.h), writing the resolved YAML back, and building the
// problem, the dynamics and the truth a mission runs on.
#include "config/scenario.h"

#include <cstdlib>
#include <stdexcept>
#include <string>

#include <yaml-cpp/yaml.h>

#include "config/scenario_check.h"
#include "config/scenario_sections.h"
#include "config/yaml_reader.h"
#include "ipas/mission.h"

namespace ipas::config {

namespace {
void ThrowFirst(const util::OptionProblems& problems) {
  if (!problems.empty()) throw ConfigError(problems.front().key + ": " + problems.front().message);
}

// The sections of the other kind are refused (kind: ipas has no ipast, time or dynamics).
void RequireSectionsOfKind(const Section& root, bool time_varying) {
  if (time_varying && root.Has("ipas"))
    root.Fail("ipas", "is only allowed with kind: ipas (use ipast:)");
  for (const char* k : {"ipast", "time", "dynamics"})
    if (!time_varying && root.Has(k)) root.Fail(k, "is only allowed with kind: ipast");
}

Scenario FromNode(const YAML::Node& root_node, const std::string& source) {
  if (!root_node || root_node.IsNull()) throw ConfigError(source + ": the scenario is empty");
  RequireUniqueKeys(root_node, "");
  Section root(root_node, "");
  Scenario s = DefaultScenario();
  ParseProblem(root, s);
  ParseEstimation(root, s);
  const bool tv = s.kind == "ipast";
  RequireSectionsOfKind(root, tv);
  if (tv) ParseTimeVarying(root, s);
  ParseStatic(root, s);
  ParseDeployment(root_node, root, s);
  ParseSecurity(root, s);
  ParseFaults(root, s);
  root.Finish();
  // IPAST's copies of the keys both kinds share.
  s.ipast.n_s = s.ipas.n_s;
  s.ipast.lambda_0 = s.ipas.lambda_0;
  s.ipast.initial = s.ipas.initial;
  s.ipast.placement_seed = s.ipas.placement_seed;
  ThrowFirst(CheckScenario(s));  // every key read: the sizes against each other too
  return s;
}
}  // namespace

void RequireValidSoFar(const Scenario& s) { ThrowFirst(CheckScenarioKeys(s)); }

Scenario DefaultScenario() {
  Scenario s;
  s.name = "ipas_illustrative";
  s.seed = 1;
  s.n_r = 20;
  s.basis.n_p = 36;
  s.ipas.n_s = 10;
  s.truth.seed = 11;
  return s;
}

Scenario LoadScenario(const std::string& file) {
  Scenario s = FromNode(LoadYamlFile(file), file);
  // security.dir relative to the scenario file, so a scenario and its credentials travel together.
  if (!s.security.dir.empty() && s.security.dir[0] != '/') {
    const std::string::size_type slash = file.rfind('/');
    const std::string base = slash == std::string::npos ? "." : file.substr(0, slash);
    std::string d = base + "/" + s.security.dir;
    char* real = ::realpath(base.c_str(), nullptr);
    if (real != nullptr) {
      d = std::string(real) + "/" + s.security.dir;
      std::free(real);
    }
    s.security.dir = d;
  }
  return s;
}

Scenario ParseScenario(const std::string& yaml_text, const std::string& source) {
  YAML::Node node;
  try {
    node = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(source + ": YAML syntax error at line " + std::to_string(e.mark.line + 1) +
                      ", column " + std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  return FromNode(node, source);
}

std::string ScenarioToYaml(const Scenario& s) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << YAML::BeginMap;
  EmitProblem(e, s);
  EmitEstimation(e, s);
  if (s.kind == "ipast") {
    EmitTimeVarying(e, s);
  } else {
    EmitStatic(e, s);
  }
  EmitDeployment(e, s.deployment);
  EmitSecurity(e, s.security);
  if (s.kind == "ipast") EmitFaults(e, s.faults);
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

StaticProblem MakeProblem(const Scenario& s) {
  field::Grid grid(s.n_r, s.lo, s.hi);
  field::BasisSet basis(s.basis, s.lo, s.hi);
  try {
    return StaticProblem(grid, basis, s.StartVertex(), s.GoalVertex(), s.offset,
                         s.basis.noise_std);
  } catch (const std::invalid_argument& e) {
    // The loader refuses more bases than grid points; wide overlapping bases show only here.
    throw ConfigError(std::string("field: ") + e.what() +
                      "; use fewer bases (field.n_p), a finer grid (grid.n_r) or narrower bases "
                      "(field.theta_guess further above sensors.noise_std)");
  }
}

field::DiscreteDynamics MakeDynamics(const Scenario& s, const StaticProblem& problem) {
  const int np = problem.basis.size();
  return field::Discretise(field::DiffusionMatrix(problem.basis, problem.grid, s.dynamics),
                           s.dynamics.q * Eigen::MatrixXd::Identity(np, np), s.ipast.dt_kf);
}

Eigen::VectorXd TruthTheta(const Scenario& s) {
  if (s.truth.kind == "list") {
    return Eigen::Map<const Eigen::VectorXd>(s.truth.theta.data(),
                                             static_cast<Eigen::Index>(s.truth.theta.size()));
  }
  return RandomTheta(s.basis.n_p, s.truth.lo, s.truth.hi, s.truth.seed);
}

}  // namespace ipas::config
