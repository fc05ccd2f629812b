// `ipas compare SCENARIO`: the same seeded IPAST mission under every estimation mode
// (centralized, local, ICF over a sweep of L, KCF) and communication graph (a disk radius
// sweep), in the in-process engine. Writes compare.csv, compare.json, timeseries.csv and
// compare.md, and draws figures with tools/plot_compare.
#pragma once

#include <string>
#include <vector>

namespace ipas::cli {

struct CompareOptions {
  std::string scenario_file;
  std::string out_dir;           // created; default chosen by the caller
  std::vector<int> rounds;       // ICF L values (empty: the scenario's estimation.rounds)
  std::vector<double> radii;     // disk radii (empty: the scenario's estimation.radius)
  std::vector<std::string> graphs;  // complete | ring | disk (empty: the scenario's graph)
  bool plot = true;
  bool progress = true;
};

// Returns 0 when every run ended (any outcome), 2 for bad options (message on stderr).
int RunCompare(const CompareOptions& options);

}  // namespace ipas::cli
