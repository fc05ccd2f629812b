// The exact dynamic programme on G x T, layer by layer over the whole DAG: the reference every
// other time-expanded planner is checked against.
#include <cstddef>
#include <cstdint>
#include <utility>

#include "planning/time_expanded_internal.h"

namespace ipas::planning::time_expanded_detail {

// Exact DP over (vertex, layer) for the policies whose waiting cost does not depend on the
// waiting duration (and for every policy without waiting). D(v, j) is the least (3.2) cost of
// being at v at layer j, u ranging over the neighbours of v:
//   D(v, j) = min( D(v, j-1) + c(x_v, t_j) + alpha_w(v, j),          (3.2), waiting
//                  min_u D(u, j-1) + c(x_v, t_j) + alpha_m )          (3.2), moving
// The goal is absorbing: the path ends at its first arrival.
TimedPath DynamicProgramme(const Setup& s, Workspace& ws) {
  TimedPath r;
  r.expanded = 1;
  const int n = s.n, l = s.n_layers;
  ws.pred.resize(static_cast<std::size_t>(n) * l);
  ws.cost_a.assign(n, kInf);
  ws.cost_b.resize(n);
  double* prev = ws.cost_a.data();
  double* cur = ws.cost_b.data();
  prev[s.start] = 0.0;
  ws.pred[s.start] = -1;
  double best = kInf;
  int best_layer = -1;
  const bool wait = s.allow_wait;
  for (int j = 1; j < l; ++j) {
    const double* cj = s.c + static_cast<std::size_t>(j) * n;
    std::int32_t* pj = ws.pred.data() + static_cast<std::size_t>(j) * n;
    long finite = 0;
    for (int v = 0; v < n; ++v) {
      double b = kInf;
      std::int32_t p = -1;
      if (wait && prev[v] < kInf) {
        b = prev[v] + (cj[v] + s.wait->Cost(v, j, 1));
        p = v;
      }
      const double move = cj[v] + s.alpha_m;
      const std::int32_t* nb = s.nbr + 4 * v;
      for (int i = 0; i < 4; ++i) {
        const int u = nb[i];
        if (u < 0) continue;
        const double x = prev[u] + move;
        if (x < b) {
          b = x;
          p = u;
        }
      }
      cur[v] = b;
      pj[v] = p;
      finite += b < kInf;
    }
    r.expanded += finite;
    if (cur[s.goal] < best) {
      best = cur[s.goal];
      best_layer = j;
    }
    cur[s.goal] = kInf;
    std::swap(prev, cur);
  }
  if (best_layer < 0) {
    r.status = PlannerStatus::kNoPathInWindow;
    return r;
  }
  r.vertices.assign(best_layer + 1, -1);
  int v = s.goal;
  for (int j = best_layer; j >= 0; --j) {
    r.vertices[j] = v;
    if (j == 0) break;
    const int u = ws.pred[static_cast<std::size_t>(j) * n + v];
    r.waits += u == v;
    v = u;
  }
  r.status = PlannerStatus::kExactSolution;
  r.arrival_layer = best_layer;
  r.cost = best;
  return r;
}

}  // namespace ipas::planning::time_expanded_detail
