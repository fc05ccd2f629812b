// The receding-horizon loop of Fig. 4.2: decompose around the vehicle, search the cell graph,
// take one fine step, and repeat; the search is bypassed while the decomposition and the plan
// still hold (Sec. 4.1.1).
#include "planning/multires.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <vector>

#include "planning/multires_internal.h"
#include "util/check.h"

namespace ipas::planning {
namespace {

using multires_detail::Decompose;
using multires_detail::MeanPyramid;
using multires_detail::PlanNode;
using multires_detail::SearchCellGraph;
using multires_detail::Significance;
using multires_detail::Workspace;

// One step along a shortest fine path to the goal, onto the neighbour with the least threat at
// the next layer (ties: lower vertex index).
int ShortestPathStep(const field::Grid& grid, const Eigen::MatrixXd& threat, int v, int layer,
                     int goal) {
  std::array<int, 4> nb;
  const int k = grid.Neighbours(v, nb);
  const int d = grid.ManhattanSteps(v, goal);
  int best = -1;
  for (int i = 0; i < k; ++i) {
    if (grid.ManhattanSteps(nb[i], goal) != d - 1) continue;
    if (best < 0 || threat(layer, nb[i]) < threat(layer, best) ||
        (threat(layer, nb[i]) == threat(layer, best) && nb[i] < best)) {
      best = nb[i];
    }
  }
  return best;
}

// The preconditions of PlanMultiresolution; *rho: the resolved window.
bool ValidInput(const field::Grid& grid, const Eigen::MatrixXd& threat, int start, int goal,
                const MultiresOptions& options, std::vector<int>* rho) {
  const int depth = options.depth;
  const int n_vertices = grid.size();
  if (depth < 1 || depth > 15 || grid.n_r() != (1 << depth)) return false;
  if (threat.cols() != n_vertices || threat.rows() < 1) return false;
  if (start < 0 || start >= n_vertices || goal < 0 || goal >= n_vertices) return false;
  if (!std::isfinite(options.alpha_m) || options.alpha_m < 0.0) return false;
  try {
    *rho = ResolvedWindow(depth, options.window);
  } catch (const std::invalid_argument&) {
    return false;
  }
  const long n_layers = threat.rows();
  if (options.allow_wait) {
    if (options.wait.kind == WaitCost::Kind::kLocation &&
        options.wait.per_vertex.size() != n_vertices) {
      return false;
    }
    if (options.wait.kind == WaitCost::Kind::kTime &&
        static_cast<long>(options.wait.per_layer.size()) < n_layers) {
      return false;
    }
  }
  for (long v = 0; v < threat.cols(); ++v) {
    for (long j = 0; j < n_layers; ++j) {
      const double c = threat(j, v);
      if (!std::isfinite(c) || c < 0.0) return false;
    }
  }
  return true;
}

// What the loop carries from one iteration to the next (the last decomposition and the plan
// being followed, with the keys they were made for) and what every search of it shares.
struct Horizon {
  const MeanPyramid& pyramid;
  int goal;
  long n_layers;
  const MultiresOptions& options;
  CellCostScale scale;

  Workspace ws;
  CellDecomposition dc;
  std::vector<int> dc_keys;
  std::vector<PlanNode> plan;
  std::size_t plan_pos = 0;
  bool plan_valid = false;
  std::vector<int> plan_keys;

  Horizon(const MeanPyramid& p, int g, long layers, const MultiresOptions& o, CellCostScale s)
      : pyramid(p), goal(g), n_layers(layers), options(o), scale(s) {}

  // Searches from v at layer j (having waited `waited` steps there), decomposing anew first if
  // the vehicle's keys changed.
  void Replan(const Significance& sig, const std::vector<int>& keys, int v, int j, int waited,
              MultiresResult* result, MultiresDiagnostics* diag) {
    if (keys != dc_keys) {
      dc = Decompose(sig);
      dc_keys = keys;
      diag->max_cells = std::max(diag->max_cells, static_cast<int>(dc.cells.size()));
    }
    ++result->searches;
    double plan_cost = 0.0;
    plan_valid = SearchCellGraph(dc, sig, pyramid, v, j, waited, goal, n_layers, options, scale,
                                 ws, &plan, &plan_cost, &result->expanded);
    plan_pos = 0;
    plan_keys = keys;
  }

  // The fine step from v at layer j that follows the plan; *on_plan: whether the vehicle is
  // still on the plan after it (not after a step into a coarse cell).
  int PlannedStep(const field::Grid& grid, int v, int j, bool* on_plan) const {
    const int n = grid.n_r();
    int next = -1;
    IPAS_DEMAND(plan_pos + 1 < plan.size());
    const PlanNode& here = plan[plan_pos];
    const PlanNode& to = plan[plan_pos + 1];
    IPAS_DEMAND(here.cell == dc.cell_of[v] && here.layer == j);
    const MultiresCell& b = dc.cells[to.cell];
    if (to.cell == here.cell) {
      next = v;  // wait
    } else if (b.q == 0) {
      next = b.l * n + b.k;
    } else {
      // Coarse next cell: it is 4-adjacent to the vehicle's single cell, and exactly one of
      // the vehicle's neighbours lies in it (a square holding two of them would hold v), so
      // that neighbour is the one fine step of a shortest fine path into the cell.
      std::array<int, 4> nb;
      const int k = grid.Neighbours(v, nb);
      for (int i = 0; i < k; ++i) {
        if (dc.cell_of[nb[i]] == to.cell) next = nb[i];
      }
    }
    *on_plan = b.q == 0;
    return next;
  }
};

// The fine step from v at layer j (the last layer being `last`): the plan's, or a step along a
// shortest fine path when there is no plan or the plan's step would leave the goal out of fine
// reach by the last layer. *on_plan: the vehicle is still on the plan after the step.
int ChooseStep(const field::Grid& grid, const Eigen::MatrixXd& threat, const Horizon& hz, int v,
               int j, int last, MultiresDiagnostics* diag, bool* on_plan) {
  const int goal = hz.goal;
  int next = -1;
  if (hz.plan_valid) {
    next = hz.PlannedStep(grid, v, j, on_plan);
  } else {
    next = ShortestPathStep(grid, threat, v, j + 1, goal);
    ++diag->fallback_steps;
  }
  IPAS_DEMAND(next >= 0);
  if (grid.ManhattanSteps(next, goal) > last - (j + 1)) {
    next = ShortestPathStep(grid, threat, v, j + 1, goal);
    ++diag->deadline_overrides;
    *on_plan = false;
  }
  return next;
}

}  // namespace

MultiresResult PlanMultiresolution(const field::Grid& grid, const Eigen::MatrixXd& threat,
                                   int start, int goal, const MultiresOptions& options) {
  return PlanMultiresolution(grid, threat, start, goal, options, nullptr,
                             CellCostScale::kCellSize);
}

MultiresResult PlanMultiresolution(const field::Grid& grid, const Eigen::MatrixXd& threat,
                                   int start, int goal, const MultiresOptions& options,
                                   MultiresDiagnostics* diagnostics, CellCostScale scale) {
  MultiresResult result;
  MultiresDiagnostics diag;
  const int depth = options.depth;
  std::vector<int> rho;
  if (!ValidInput(grid, threat, start, goal, options, &rho)) return result;
  const long n_layers = threat.rows();

  const int last = static_cast<int>(n_layers - 1);
  const int n = grid.n_r();
  result.vertices = {start};
  if (start == goal) {
    result.status = PlannerStatus::kExactSolution;
    if (diagnostics) *diagnostics = diag;
    return result;
  }
  if (grid.ManhattanSteps(start, goal) > last) {
    result.status = PlannerStatus::kNoPathInWindow;
    if (diagnostics) *diagnostics = diag;
    return result;
  }

  const MeanPyramid pyramid(threat, depth);
  Horizon hz(pyramid, goal, n_layers, options, scale);

  int v = start;
  int j = 0;
  int waited = 0;  // consecutive waiting steps just executed at v
  result.status = PlannerStatus::kExactSolution;
  while (v != goal) {
    if (j >= last) {  // unreachable: every executed step keeps the goal within reach
      result.status = PlannerStatus::kNoPathInWindow;
      break;
    }
    const Significance sig(depth, rho, v % n, v / n);
    const std::vector<int> keys = sig.Keys();
    // Sec. 4.1.1 bypass: the same decomposition gives the same cell graph and costs, and the
    // vehicle sits on the previous plan, so that plan's tail is still optimal.
    const bool reuse = options.bypass && hz.plan_valid && keys == hz.plan_keys;
    if (reuse) {
      ++result.bypassed;
    } else {
      hz.Replan(sig, keys, v, j, waited, &result, &diag);
    }

    bool on_plan = false;
    const int next = ChooseStep(grid, threat, hz, v, j, last, &diag, &on_plan);

    // True (3.2) cost of the executed fine step.
    if (next == v) {
      ++waited;
      result.cost += threat(j + 1, v) + options.wait.Cost(v, j + 1, waited);
    } else {
      waited = 0;
      result.cost += threat(j + 1, next) + options.alpha_m;
    }
    if (on_plan) {
      ++hz.plan_pos;
    } else {
      hz.plan_valid = false;
    }
    v = next;
    ++j;
    result.vertices.push_back(v);
  }
  if (diagnostics) *diagnostics = diag;
  return result;
}

}  // namespace ipas::planning
