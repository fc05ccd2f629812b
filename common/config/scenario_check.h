// The checks of a scenario's own structs (TruthSpec, Deployment, Security, Faults) and of the
// whole Scenario. CheckScenario applies every options check of the scenario (the IPAS and IPAST
// options, the network, the basis and the dynamics too) and names each problem by its YAML path
// ("sensors.n_s"), so its first problem is what the loader refuses a scenario with; the loader
// calls it as it reads (scenario_sections.h). The section checks name their keys relative to
// the struct ("inject[0].tick"); those whose messages name another key take a KeyNamer
// (util/option_problem.h) for it. RequireValid throws std::invalid_argument("path: message").
// What only YAML can get wrong (a wrong type, an unknown key, a key given where it is not
// allowed, a process spelled wrong) stays in the loader.
#pragma once

#include <cstddef>

#include "config/scenario.h"
#include "util/option_problem.h"

namespace ipas::config {

// The allowed values of the scenario's own numbers (the top-level keys and its sections').
struct ScenarioRanges {
  static constexpr util::Range workspace = util::Range::Any();  // lo < hi
  static constexpr util::IntRange n_r{2, 1000};
  static constexpr util::Range offset = util::Range::AtLeast(0.0);
  // start and goal: a column and a row of the grid.
  static util::IntRange GridIndex(int side) { return {0, side - 1}; }
};

struct DeploymentRanges {
  static constexpr util::IntRange domain{0, 232};  // DDS domain ids; -1 in the struct: not set
  static constexpr util::IntRange port{1, 65535};
};

struct FaultRanges {
  static constexpr util::Range report_timeout = util::Range::OpenClosed(0.0, 3600.0);  // s
  static constexpr util::IntRange actor_restarts{0, 100};
  static constexpr util::IntRange sensor_restarts{0, 100};  // per sensor
  static constexpr std::size_t max_inject = 1000;
  static constexpr util::Range seconds = util::Range::Closed(0.0, 3600.0);  // a stop's length
  static util::IntRange Sensor(int n_s) { return {0, n_s - 1}; }
  // Tick 0 is the start-up, where every process waits its full --wait for the others.
  static util::IntRange Tick(int final_tick) { return {1, final_tick}; }
};

// kind random: finite bounds with lo < hi; kind list: n_p finite values.
util::OptionProblems CheckTruth(const TruthSpec& truth, int n_p);

// The discovery and the domain (unset: -1), and when present: host names, every sensor a
// sensor of the mission's n_s, every process on exactly one host, and with discovery server
// a server host among the hosts, an IPv4 address and a port.
util::OptionProblems CheckDeployment(const Deployment& deployment, int n_s);

// dir is a path without control characters or spaces at either end, required when enabled.
util::OptionProblems CheckSecurity(const Security& security, const util::KeyNamer& name = nullptr);

// report_timeout, actor_restarts, sensor_restarts, and every injected fault: a sensor of n_s (process sensor), a
// tick in [1, final_tick], a kind, a stop's seconds > 0, and no more actor kills than restarts.
util::OptionProblems CheckFaults(const Faults& faults, int n_s, int final_tick,
                                 const util::KeyNamer& name = nullptr);

// Every problem of the scenario, each named by its YAML path, in the order of the YAML sections.
// A check that needs another key's value (the truth's n_p, the start's n_r, the faults' ticks)
// is skipped while that key has a problem. Last, the sizes against each other (CheckSizes,
// config/scenario_limits.h); what the machine allows is CheckMachine's, not this.
util::OptionProblems CheckScenario(const Scenario& scenario);
void RequireValid(const Scenario& scenario);

}  // namespace ipas::config
