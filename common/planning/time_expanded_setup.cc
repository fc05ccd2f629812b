// Validation of a time-expanded problem and its translation into the planners' own layout: the
// threat table transposed layer-major, the neighbour table and the steps to the goal.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "planning/time_expanded_internal.h"

namespace ipas::planning::time_expanded_detail {
namespace {

bool NonNegativeFinite(double x) { return x >= 0.0 && std::isfinite(x); }

bool ValidWait(const WaitCost& w, int n, int n_layers) {
  switch (w.kind) {
    case WaitCost::Kind::kConstant:
      return NonNegativeFinite(w.alpha_w);
    case WaitCost::Kind::kLocation:
      if (w.per_vertex.size() != n) return false;
      for (int v = 0; v < n; ++v)
        if (!NonNegativeFinite(w.per_vertex[v])) return false;
      return true;
    case WaitCost::Kind::kTime:
      if (w.per_layer.size() != static_cast<std::size_t>(n_layers)) return false;
      for (double x : w.per_layer)
        if (!NonNegativeFinite(x)) return false;
      return true;
    case WaitCost::Kind::kDuration:
      return NonNegativeFinite(w.alpha_w) &&
             (w.shape == WaitCost::Shape::kLinear || w.shape == WaitCost::Shape::kConcave ||
              w.shape == WaitCost::Shape::kConvex);
  }
  return false;
}

// Copies threat into ws.threat layer-major and reports its least and largest entry; false
// unless every entry is finite and non-negative.
bool CopyLayerMajor(const Eigen::MatrixXd& threat, int n, int l, Workspace& ws, double* lo_out,
                    double* hi_out) {
  const std::size_t states = static_cast<std::size_t>(n) * l;
  ws.threat.resize(states);
  // Blocked transposition: kBlock columns are read as parallel streams and written as
  // contiguous runs, instead of one scattered write per entry.
  constexpr int kBlock = 16;
  double lo = kInf, hi = 0.0;
  bool finite_non_negative = true;
  const double* src = threat.data();  // column-major: threat(j, v) = src[v * n_layers + j]
  for (int v0 = 0; v0 < n; v0 += kBlock) {
    const int v1 = std::min(n, v0 + kBlock);
    for (int j = 0; j < l; ++j) {
      double* dst = ws.threat.data() + static_cast<std::size_t>(j) * n;
      for (int v = v0; v < v1; ++v) {
        const double x = src[static_cast<std::size_t>(v) * l + j];
        finite_non_negative &= x >= 0.0 && x <= std::numeric_limits<double>::max();
        lo = std::min(lo, x);
        hi = std::max(hi, x);
        dst[v] = x;
      }
    }
  }
  *lo_out = lo;
  *hi_out = hi;
  return finite_non_negative;
}

// The largest one-step waiting cost (for kDuration: the first step's), 0 without waiting.
double MaxWait(const TimeExpandedProblem& p, int n) {
  double max_wait = 0.0;
  if (p.allow_wait) {
    switch (p.wait.kind) {
      case WaitCost::Kind::kLocation:
        max_wait = n > 0 ? p.wait.per_vertex.maxCoeff() : 0.0;
        break;
      case WaitCost::Kind::kTime:
        max_wait = *std::max_element(p.wait.per_layer.begin(), p.wait.per_layer.end());
        break;
      default:
        max_wait = p.wait.alpha_w;
    }
  }
  return max_wait;
}

}  // namespace

bool Prepare(const TimeExpandedProblem& p, Workspace& ws, Setup* s) {
  if (p.grid == nullptr || p.threat == nullptr) return false;
  const field::Grid& grid = *p.grid;
  const Eigen::MatrixXd& threat = *p.threat;
  const int n = grid.size();
  const Eigen::Index n_layers = threat.rows();
  if (threat.cols() != n || n_layers < 1) return false;
  if (static_cast<double>(n) * static_cast<double>(n_layers) >= 2147483647.0) return false;
  const int l = static_cast<int>(n_layers);
  if (p.start < 0 || p.start >= n || p.goal < 0 || p.goal >= n) return false;
  if (!NonNegativeFinite(p.alpha_m)) return false;
  if (p.allow_wait && !ValidWait(p.wait, n, l)) return false;

  double lo = kInf, hi = 0.0;
  if (!CopyLayerMajor(threat, n, l, ws, &lo, &hi)) return false;
  ws.nbr.assign(static_cast<std::size_t>(4) * n, -1);
  ws.to_goal.resize(n);
  std::array<int, 4> nb;
  for (int v = 0; v < n; ++v) {
    const int k = grid.Neighbours(v, nb);
    for (int i = 0; i < k; ++i) ws.nbr[4 * v + i] = nb[i];
    ws.to_goal[v] = grid.ManhattanSteps(v, p.goal);
  }
  s->n = n;
  s->n_layers = l;
  s->start = p.start;
  s->goal = p.goal;
  s->alpha_m = p.alpha_m;
  s->min_threat = lo;
  s->max_threat = hi;
  s->max_wait = MaxWait(p, n);
  s->wait = &p.wait;
  s->allow_wait = p.allow_wait;
  s->c = ws.threat.data();
  s->nbr = ws.nbr.data();
  s->to_goal = ws.to_goal.data();
  return true;
}

}  // namespace ipas::planning::time_expanded_detail
