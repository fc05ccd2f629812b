// The check of estimation::NetworkOptions (the scenario's estimation.{rounds, radius, kcf_gain}):
// what the scenario loader refuses in YAML, for options built in code too. Returns every problem,
// each key relative to the struct ("rounds"); RequireValid throws std::invalid_argument
// ("key: message") with the first. The mode and the graph are enumerations and not checked.
#pragma once

#include "estimation/network.h"
#include "util/option_problem.h"

namespace ipas::estimation {

// The allowed values of NetworkOptions' numbers.
struct NetworkOptionRanges {
  static constexpr util::IntRange rounds{1, 10000};                   // ICF consensus rounds L
  static constexpr util::Range radius = util::Range::Above(0.0);      // disk graph range
  static constexpr util::Range kcf_gain = util::Range::AtLeast(0.0);  // KCF epsilon
};

// rounds, radius, kcf_gain (no message names another option, so there is no KeyNamer).
util::OptionProblems CheckNetworkOptions(const NetworkOptions& options);
void RequireValid(const NetworkOptions& options);

}  // namespace ipas::estimation
