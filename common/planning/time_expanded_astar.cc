// A* on G x T for waiting costs that do not depend on the waiting duration: the admissible
// heuristics, the open list's bucket width, and the search over (vertex, layer) states.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "planning/time_expanded_internal.h"

namespace ipas::planning::time_expanded_detail {

// Admissible and consistent heuristics (every move costs at least alpha_m + min threat, every
// wait at least 0): Manhattan steps x (alpha_m + min threat), or (3.3) alpha_m x Euclidean
// distance to the goal in grid steps (the dissertation's (3.3) is in workspace units; ours is
// divided by delta, the same in steps and tighter, still below the Manhattan step count).
void FillHeuristic(const Setup& s, const field::Grid& grid, Heuristic kind, Workspace& ws) {
  ws.h.resize(s.n);
  const double per_step = s.alpha_m + s.min_threat;
  const int gc = grid.Col(s.goal), gr = grid.Row(s.goal);
  for (int v = 0; v < s.n; ++v) {
    if (kind == Heuristic::kManhattan) {
      ws.h[v] = s.to_goal[v] * per_step;
    } else {
      const double dc = grid.Col(v) - gc, dr = grid.Row(v) - gr;
      ws.h[v] = s.alpha_m * std::sqrt(dc * dc + dr * dr);
    }
  }
}

// One edge raises f by at most about max threat + alpha_m + max wait; buckets of 1/2048 of that
// hold one or two states each on the Sec. 6.2.1 fields (measured fastest there), and the circle
// covers four such spans. Only the speed depends on the width, never the order.
double QueueWidth(const Setup& s) { return (s.max_threat + s.alpha_m + s.max_wait) / 2048.0; }

namespace {

struct Search {
  const Setup& s;
  Workspace& ws;
  std::uint32_t open_mark, closed_mark;

  Search(const Setup& setup, Workspace& w, std::size_t states) : s(setup), ws(w) {
    ws.BeginSearch(states);
    open_mark = 2 * ws.gen;
    closed_mark = 2 * ws.gen + 1;
    ws.heap.Reset(ws.h[s.start], QueueWidth(s));
  }

  void Relax(std::int32_t t, int layer, int vertex, double g, std::int32_t from) {
    Node& m = ws.nodes[t];
    if (m.mark == closed_mark) return;
    if (m.mark != open_mark || g < m.g) {
      m.g = g;
      m.pred = from;
      m.mark = open_mark;
      ws.heap.Push({g + ws.h[vertex], t, layer});
    }
  }

  // Pops the next state to expand, or false when the open list is empty.
  bool Pop(HeapItem* item) {
    while (ws.heap.Pop(item)) {
      Node& nd = ws.nodes[item->state];
      if (nd.mark == closed_mark) continue;
      nd.mark = closed_mark;
      return true;
    }
    return false;
  }
};

}  // namespace

// A* on G x T over (vertex, layer) states, for waiting costs that do not depend on the waiting
// duration. States that cannot reach the goal before the last layer are never generated.
TimedPath AStar(const Setup& s, Workspace& ws, Prune prune) {
  TimedPath r;
  const int n = s.n, l = s.n_layers;
  Search search(s, ws, static_cast<std::size_t>(n) * l);
  search.Relax(s.start, 0, s.start, 0.0, -1);
  HeapItem it;
  std::int32_t found = -1;
  while (search.Pop(&it)) {
    ++r.expanded;
    const int j = it.layer;
    const int v = it.state - j * n;
    if (v == s.goal) {
      found = it.state;
      break;
    }
    if (j == l - 1) continue;
    const double g = ws.nodes[it.state].g;
    const int nl = j + 1, remaining = l - 1 - nl;
    const double* cn = s.c + static_cast<std::size_t>(nl) * n;
    const std::int32_t base = nl * n;
    if (s.allow_wait && s.to_goal[v] <= remaining) {
      const double wc = s.wait->Cost(v, nl, 1);
      if (!WaitPruned(s, prune, v, j, wc))
        search.Relax(base + v, nl, v, g + (cn[v] + wc), it.state);
    }
    const std::int32_t* nb = s.nbr + 4 * v;
    for (int i = 0; i < 4; ++i) {
      const int u = nb[i];
      if (u < 0 || s.to_goal[u] > remaining) continue;
      search.Relax(base + u, nl, u, g + (cn[u] + s.alpha_m), it.state);
    }
  }
  if (found < 0) {
    r.status = PlannerStatus::kNoPathInWindow;
    return r;
  }
  const int arrival = found / n;
  r.vertices.assign(arrival + 1, -1);
  r.cost = ws.nodes[found].g;
  for (std::int32_t t = found; t >= 0; t = ws.nodes[t].pred) {
    const int j = t / n, v = t - j * n;
    r.vertices[j] = v;
    if (j < arrival) r.waits += r.vertices[j + 1] == v;
  }
  r.status = PlannerStatus::kExactSolution;
  r.arrival_layer = arrival;
  return r;
}

}  // namespace ipas::planning::time_expanded_detail
