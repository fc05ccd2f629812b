// The local no-wait pruning (3.9) of the time-expanded A*, in its loose and strict forms (see
// Prune in time_expanded_internal.h): an approximation whose loss the studies report.
#include <cstddef>

#include "planning/time_expanded_internal.h"

namespace ipas::planning::time_expanded_detail {

bool WaitPruned(const Setup& s, Prune prune, int k, int j, double alpha_w) {
  if (prune == Prune::kNone) return false;
  // A wait into the last layer (j + 1 = n_layers - 1) can never be followed by a move.
  if (j + 2 > s.n_layers - 1) return true;
  const double* c1 = s.c + static_cast<std::size_t>(j + 1) * s.n;
  const double* c2 = s.c + static_cast<std::size_t>(j + 2) * s.n;
  bool any = false, all = true;
  for (int i = 0; i < 4; ++i) {
    const int l = s.nbr[4 * k + i];
    if (l < 0) continue;
    const bool holds = alpha_w + c1[k] + c2[l] - c1[l] >= 0.0;  // (3.9)
    any = any || holds;
    all = all && holds;
  }
  return prune == Prune::kLoose ? any : all;
}

}  // namespace ipas::planning::time_expanded_detail
