// `ipas bench authors-waiting DIR`: rebuilds the fields that tools/compare_authors_waiting
// exported from the authors' released Sec. 6.2.1 study code (run in Octave), and checks that
// ipas's field and planners give their values and costs: the sampled field, the no-wait search
// (their astar_tvc, our Dijkstra on G), the exhaustive waiting search (our exact dynamic
// programme) and their 'loose' pruned search.
#pragma once

#include <string>

namespace ipas::study {

struct AuthorsWaitingOptions {
  std::string dir;   // field_<seed>.txt records (and field_<seed>.bin full tables, if present)
  std::string csv;   // optional per-field rows
  double value_tol = 1e-9;  // absolute, on the rescaled field in [min_assigned, 1]
  double cost_tol = 1e-9;   // relative
};

// Prints a markdown table, one row per field; returns 0 when every field agrees, 1 when one
// does not, 2 when DIR holds no record or a record cannot be read. Records without their costs
// (their draws only, tools/authors_waiting/draw_fields.m) are planned and counted, not compared.
int RunAuthorsWaiting(const AuthorsWaitingOptions& options);

}  // namespace ipas::study
