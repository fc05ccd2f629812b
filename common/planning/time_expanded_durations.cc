// The time-expanded planners for duration-dependent waiting costs (Fig. 3.1c/d), where the cost
// of a waiting step depends on how long the vehicle has already waited there: the exact
// programme over (vertex, layer, waiting steps) and A* over arrivals and waiting states.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>

#include "planning/time_expanded_internal.h"

namespace ipas::planning::time_expanded_detail {
namespace {

// ws.best[u], ws.best_w[u]: the least cost of being at u at layer j - 1 over the waiting steps
// w < j taken there (prev holds layer j - 1), and the least such w.
void BestOverWaits(const double* prev, int n, int l, int j, Workspace& ws) {
  for (int u = 0; u < n; ++u) {
    const double* pu = prev + static_cast<std::size_t>(u) * l;
    double b = kInf;
    int bw = -1;
    for (int w = 0; w < j; ++w)
      if (pu[w] < b) {
        b = pu[w];
        bw = w;
      }
    ws.best[u] = b;
    ws.best_w[u] = bw;
  }
}

// The path of the duration programme that reaches the goal at best_layer, walked back from the
// goal: a w >= 1 state came from the same vertex one waiting step earlier, a w = 0 state from
// its stored predecessor.
void TraceDuration(const Setup& s, const Workspace& ws, int best_layer, TimedPath* r) {
  const int n = s.n;
  r->vertices.assign(best_layer + 1, -1);
  int v = s.goal, w = 0;
  for (int j = best_layer; j >= 0; --j) {
    r->vertices[j] = v;
    if (j == 0) break;
    if (w > 0) {
      --w;
      ++r->waits;
    } else {
      const std::size_t k = static_cast<std::size_t>(j) * n + v;
      v = ws.pred[k];
      w = ws.pred_w[k];
    }
  }
}

// The open list and the records of one duration-dependent A* search (see AStarDuration).
struct DurationSearch {
  const Setup& s;
  Workspace& ws;
  std::uint32_t open_mark, closed_mark;
  const double* h;
  BucketQueue<DurationItem>& open;

  DurationSearch(const Setup& setup, Workspace& w, std::size_t states)
      : s(setup), ws(w), open(w.duration_heap) {
    ws.BeginSearch(states);
    if (ws.stays.size() < states) ws.stays.resize(states, Stay{0.0, 0, 0});
    open_mark = 2 * ws.gen;
    closed_mark = 2 * ws.gen + 1;
    h = ws.h.data();
    open.Reset(h[s.start], QueueWidth(s));
  }

  // An arrival at v (state t) by a move from the arrival `from`, at cost g.
  void Arrive(std::int32_t t, int v, double g, std::int32_t from) {
    Node& m = ws.nodes[t];
    if (m.mark == closed_mark) return;
    if (m.mark != open_mark || g < m.g) {
      m = Node{g, from, open_mark};
      open.Push({g + h[v], g, t, -1});
    }
  }

  // A waiting state at t with cost g after `waited` steps that a recorded one dominates.
  bool Dominated(std::int32_t t, double g, int waited) const {
    const Stay& st = ws.stays[t];
    return st.mark == open_mark && st.g <= g && st.waited <= waited;
  }

  // Pushes the successors of the state at t = (v, d), of cost g, `waited` steps after its
  // arrival: the moves to the neighbours and, unless pruned, one more waiting step.
  void Expand(std::int32_t t, int d, int v, double g, int waited, Prune prune) {
    const int n = s.n, l = s.n_layers;
    const int nl = d + 1, remaining = l - 1 - nl;
    const double* cn = s.c + static_cast<std::size_t>(nl) * n;
    const std::int32_t origin = t - waited * n;  // the arrival (v, d - waited)
    const std::int32_t* nb = s.nbr + 4 * v;
    for (int i = 0; i < 4; ++i) {
      const int u = nb[i];
      if (u < 0 || s.to_goal[u] > remaining) continue;
      Arrive(nl * n + u, u, g + (cn[u] + s.alpha_m), origin);
    }
    if (s.to_goal[v] > remaining) return;
    const double wc = s.wait->Cost(v, nl, waited + 1);
    if (WaitPruned(s, prune, v, d, wc)) return;
    const double gw = g + (cn[v] + wc);
    const std::int32_t tw = nl * n + v;
    if (!Dominated(tw, gw, waited + 1)) open.Push({gw + h[v], gw, tw, waited + 1});
  }
};

}  // namespace

// Exact DP for duration-dependent waiting: the state is (vertex, layer, w) with w the waiting
// steps since the vehicle arrived at the vertex (0: it has just arrived by a move, or it is the
// start). w <= j always holds at layer j, so w is capped at n_layers - 1 without loss:
//   C(v, j, 0) = min_u min_w C(u, j-1, w) + c(x_v, t_j) + alpha_m
//   C(v, j, w) = C(v, j-1, w-1) + c(x_v, t_j) + alpha_w shape(w),   w >= 1
// Two layers of n x n_layers costs are kept; the predecessor of a w >= 1 state is implied, so
// only the w = 0 states store theirs.
TimedPath DynamicProgrammeDuration(const Setup& s, Workspace& ws) {
  TimedPath r;
  r.expanded = 1;
  const int n = s.n, l = s.n_layers;
  const std::size_t per_layer = static_cast<std::size_t>(n) * l;
  ws.cost_a.assign(per_layer, kInf);
  ws.cost_b.assign(per_layer, kInf);
  ws.pred.resize(per_layer);
  ws.pred_w.resize(per_layer);
  ws.best.resize(n);
  ws.best_w.resize(n);
  ws.wait_of_duration.resize(l);
  for (int w = 1; w < l; ++w) ws.wait_of_duration[w] = s.wait->Cost(0, 0, w);
  const double* dw = ws.wait_of_duration.data();
  double* prev = ws.cost_a.data();
  double* cur = ws.cost_b.data();
  prev[static_cast<std::size_t>(s.start) * l] = 0.0;
  double best = kInf;
  int best_layer = -1;
  for (int j = 1; j < l; ++j) {
    BestOverWaits(prev, n, l, j, ws);
    const double* cj = s.c + static_cast<std::size_t>(j) * n;
    long finite = 0;
    for (int v = 0; v < n; ++v) {
      double* cv = cur + static_cast<std::size_t>(v) * l;
      const double* pv = prev + static_cast<std::size_t>(v) * l;
      const double move = cj[v] + s.alpha_m;
      double b = kInf;
      std::int32_t p = -1, pw = -1;
      const std::int32_t* nb = s.nbr + 4 * v;
      for (int i = 0; i < 4; ++i) {
        const int u = nb[i];
        if (u < 0) continue;
        const double x = ws.best[u] + move;
        if (x < b) {
          b = x;
          p = u;
          pw = ws.best_w[u];
        }
      }
      cv[0] = b;
      finite += b < kInf;
      ws.pred[static_cast<std::size_t>(j) * n + v] = p;
      ws.pred_w[static_cast<std::size_t>(j) * n + v] = pw;
      for (int w = 1; w <= j; ++w) {
        const double x = pv[w - 1];
        cv[w] = x < kInf ? x + (cj[v] + dw[w]) : kInf;
        finite += x < kInf;
      }
    }
    r.expanded += finite;
    double* cg = cur + static_cast<std::size_t>(s.goal) * l;
    if (cg[0] < best) {
      best = cg[0];
      best_layer = j;
    }
    std::fill(cg, cg + l, kInf);  // the goal is absorbing: it neither waits nor moves on
    std::swap(prev, cur);
  }
  if (best_layer < 0) {
    r.status = PlannerStatus::kNoPathInWindow;
    return r;
  }
  TraceDuration(s, ws, best_layer, &r);
  r.status = PlannerStatus::kExactSolution;
  r.arrival_layer = best_layer;
  r.cost = best;
  return r;
}

// A* for duration-dependent waiting. States are arrivals (v, a), "arrived at v at layer a by a
// move, or the start", which keep the predecessor arrival, and waiting states (v, d, w) on the
// open list with their own cost, w = d - a steps after the arrival (v, a):
//   (v, d, w) -> (v, d+1, w+1)  at c(x_v, t_{d+1}) + alpha_w shape(w+1)   (waiting)
//   (v, d, w) -> (u, d+1)       at c(x_u, t_{d+1}) + alpha_m              (an arrival)
// Both kinds have f = g + h(v) and every edge keeps the heuristics consistent. A waiting state
// is dropped when another one at the same (vertex, layer) was no dearer with no more waiting
// behind it: the per-step waiting cost never falls with more waiting (every shape is
// non-decreasing) and (3.9) holds no more often for a cheaper wait, so that state can continue
// every way this one can at no greater cost. States at one (vertex, layer) pop in order of g, so
// keeping one record per (vertex, layer), the one with the fewest waiting steps, suffices.
TimedPath AStarDuration(const Setup& s, Workspace& ws, Prune prune) {
  TimedPath r;
  const int n = s.n, l = s.n_layers;
  const std::size_t states = static_cast<std::size_t>(n) * l;
  DurationSearch search(s, ws, states);
  const std::uint32_t open_mark = search.open_mark, closed_mark = search.closed_mark;
  search.Arrive(s.start, s.start, 0.0, -1);
  DurationItem it;
  std::int32_t found = -1;
  while (search.open.Pop(&it)) {
    const std::int32_t t = it.state;
    const int d = t / n, v = t - d * n;
    int waited;
    double g;
    if (it.waited < 0) {
      Node& nd = ws.nodes[t];
      if (nd.mark == closed_mark) continue;
      nd.mark = closed_mark;
      if (v == s.goal) {
        ++r.expanded;
        found = t;
        break;
      }
      waited = 0;
      g = nd.g;
    } else {
      waited = it.waited;
      g = it.g;
      if (search.Dominated(t, g, waited)) continue;
    }
    ++r.expanded;
    Stay& st = ws.stays[t];
    if (st.mark != open_mark || waited < st.waited || (waited == st.waited && g < st.g))
      st = Stay{g, waited, open_mark};
    if (d == l - 1) continue;
    search.Expand(t, d, v, g, waited, prune);
  }
  if (found < 0) {
    r.status = PlannerStatus::kNoPathInWindow;
    return r;
  }
  const int arrival = found / n;
  r.vertices.assign(arrival + 1, -1);
  r.cost = ws.nodes[found].g;
  int later = arrival;  // layer of the arrival after the current one
  for (std::int32_t t = found; t >= 0; t = ws.nodes[t].pred) {
    const int j = t / n, v = t - j * n;
    const int stay_until = (t == found) ? j : later - 1;
    for (int k = j; k <= stay_until; ++k) r.vertices[k] = v;
    r.waits += stay_until - j;
    later = j;
  }
  r.status = PlannerStatus::kExactSolution;
  r.arrival_layer = arrival;
  return r;
}

}  // namespace ipas::planning::time_expanded_detail
