// One search of the cell graph x time (Fig. 4.2, line 5): the (4.8) edge costs over each cell's
// traversal layers, waiting only on single cells, and the exact layer-by-layer sweep.
#include <cstddef>
#include <limits>
#include <vector>

#include "planning/multires.h"
#include "planning/multires_internal.h"

namespace ipas::planning {
namespace multires_detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Sizes the search tables for the layers j0..n_layers-1 (r = 0..R-1 relative to j0) and fills
// each cell's c_bar over them and its prefix sums.
void FillSeries(const CellDecomposition& dc, const Significance& sig, const MeanPyramid& pyramid,
                int j0, long n_layers, Workspace& ws) {
  const int n_cells = static_cast<int>(dc.cells.size());
  const long R = n_layers - j0;  // relative layers r = 0..R-1
  const std::size_t total = static_cast<std::size_t>(n_cells) * R;
  ws.series.resize(total);
  ws.prefix.resize(total);
  ws.arrive.assign(total, kInf);
  ws.present.assign(total, kInf);
  ws.arrive_from_cell.assign(total, -1);
  ws.arrive_from_r.assign(total, -1);
  ws.present_from_r.assign(total, -1);
  for (int c = 0; c < n_cells; ++c) {
    double* s = &ws.series[static_cast<std::size_t>(c) * R];
    double* p = &ws.prefix[static_cast<std::size_t>(c) * R];
    CellSeries(pyramid, sig, dc.cells[c], j0, n_layers, s);
    p[0] = 0.0;
    for (long r = 1; r < R; ++r) p[r] = p[r - 1] + s[r];
  }
}

// The layer-by-layer sweep from the vehicle's cell at r = 0: the least cost of entering and of
// being in every cell at every relative layer r, with the predecessors the plan is read from.
void Sweep(const CellDecomposition& dc, int start_cell, int goal_cell, int j0, int waited0,
           long R, const MultiresOptions& options, CellCostScale scale, Workspace& ws,
           long* expanded) {
  const int n_cells = static_cast<int>(dc.cells.size());
  const int n = 1 << dc.depth;
  auto at = [R](int c, long r) { return static_cast<std::size_t>(c) * R + r; };
  const bool duration = options.wait.kind == WaitCost::Kind::kDuration;
  auto fine_vertex = [n](const MultiresCell& b) { return b.l * n + b.k; };
  for (long r = 0; r < R; ++r) {
    for (int c = 0; c < n_cells; ++c) {
      const MultiresCell& cell = dc.cells[c];
      const std::size_t i = at(c, r);
      const bool can_wait = options.allow_wait && cell.q == 0 && c != goal_cell;
      if (ws.arrive[i] < ws.present[i]) {
        ws.present[i] = ws.arrive[i];
        ws.present_from_r[i] = static_cast<int>(r);
      }
      // (4.8) waiting, |W| = 1: c(x, t) + alpha_w for each layer spent, with c_bar for c (they
      // agree on single cells when the windows nest). Only kDuration reads the wait count.
      if (can_wait && !duration && r > 0 && ws.present[i - 1] < kInf) {
        const int layer = static_cast<int>(j0 + r);
        const double cand = ws.present[i - 1] + ws.series[i] +
                            options.wait.Cost(fine_vertex(cell), layer, 1);
        if (cand < ws.present[i]) {
          ws.present[i] = cand;
          ws.present_from_r[i] = ws.present_from_r[i - 1];
        }
      }
      if (can_wait && duration && ws.arrive[i] < kInf) {
        // The cost of a waiting step depends on how long the vehicle has waited, so every
        // arrival starts its own chain (the start continues the executed wait count).
        const int offset = (c == start_cell && r == 0) ? waited0 : 0;
        double acc = ws.arrive[i];
        for (long t = r + 1; t < R; ++t) {
          const int layer = static_cast<int>(j0 + t);
          acc += ws.series[at(c, t)] +
                 options.wait.Cost(fine_vertex(cell), layer, static_cast<int>(t - r) + offset);
          if (acc < ws.present[at(c, t)]) {
            ws.present[at(c, t)] = acc;
            ws.present_from_r[at(c, t)] = static_cast<int>(r);
          }
        }
      }
      const double here = ws.present[i];
      if (here == kInf || c == goal_cell) continue;
      ++*expanded;
      for (int b : dc.neighbours[c]) {
        const MultiresCell& nb = dc.cells[b];
        const int s = nb.side();
        if (r + s >= R) continue;
        // (4.8) moving: (c_l(t) + alpha_m) |W(l)|, c_l the mean of c_bar over the cell and over
        // the s layers r+1..r+s the traversal takes (|W| replaced by s for kSideLength).
        const std::size_t bi = at(b, r);
        const double mean = s == 1 ? ws.series[bi + 1]
                                   : (ws.prefix[bi + s] - ws.prefix[bi]) / s;
        const double factor = scale == CellCostScale::kCellSize ? nb.size() : s;
        const double cand = here + (mean + options.alpha_m) * factor;
        const std::size_t bj = bi + s;
        if (cand < ws.arrive[bj]) {
          ws.arrive[bj] = cand;
          ws.arrive_from_cell[bj] = c;
          ws.arrive_from_r[bj] = static_cast<int>(r);
        }
      }
    }
  }
}

// The plan that reaches the goal's cell at best_r, walked back through each arrival and the
// waits that preceded the move.
void TracePlan(const Workspace& ws, int goal_cell, int j0, long best_r, long R,
               std::vector<PlanNode>* plan) {
  auto at = [R](int c, long r) { return static_cast<std::size_t>(c) * R + r; };
  std::vector<PlanNode> back;
  int c = goal_cell;
  long r = best_r;
  back.push_back({c, static_cast<int>(j0 + r)});
  while (true) {
    const std::size_t i = at(c, r);
    const int pc = ws.arrive_from_cell[i];
    const int pr = ws.arrive_from_r[i];
    if (pc < 0) break;  // (start cell, 0)
    const int w0 = ws.present_from_r[at(pc, pr)];
    for (int t = pr; t >= w0; --t) back.push_back({pc, j0 + t});
    c = pc;
    r = w0;
  }
  plan->assign(back.rbegin(), back.rend());
}

}  // namespace

bool SearchCellGraph(const CellDecomposition& dc, const Significance& sig,
                     const MeanPyramid& pyramid, int vehicle, int j0, int waited0, int goal,
                     long n_layers, const MultiresOptions& options, CellCostScale scale,
                     Workspace& ws, std::vector<PlanNode>* plan, double* plan_cost,
                     long* expanded) {
  const long R = n_layers - j0;  // relative layers r = 0..R-1
  FillSeries(dc, sig, pyramid, j0, n_layers, ws);
  auto at = [R](int c, long r) { return static_cast<std::size_t>(c) * R + r; };
  const int start_cell = dc.cell_of[vehicle];
  const int goal_cell = dc.cell_of[goal];
  ws.arrive[at(start_cell, 0)] = 0.0;

  Sweep(dc, start_cell, goal_cell, j0, waited0, R, options, scale, ws, expanded);

  long best_r = -1;
  double best = kInf;
  for (long r = 1; r < R; ++r) {
    if (ws.arrive[at(goal_cell, r)] < best) {
      best = ws.arrive[at(goal_cell, r)];
      best_r = r;
    }
  }
  plan->clear();
  *plan_cost = best;
  if (best_r < 0) return false;
  TracePlan(ws, goal_cell, j0, best_r, R, plan);
  return true;
}

}  // namespace multires_detail

using multires_detail::MeanPyramid;
using multires_detail::PlanNode;
using multires_detail::SearchCellGraph;
using multires_detail::Significance;
using multires_detail::Workspace;

CellGraphPlan PlanCellGraph(const CellDecomposition& cells, const std::vector<int>& window,
                            const Eigen::MatrixXd& threat, int vehicle, int layer, int waited,
                            int goal, const MultiresOptions& options, CellCostScale scale) {
  CellGraphPlan out;
  const int depth = cells.depth;
  const int n = 1 << depth;
  if (depth < 1 || threat.cols() != n * n || vehicle < 0 || vehicle >= n * n || goal < 0 ||
      goal >= n * n || layer < 0 || layer >= threat.rows() || waited < 0 ||
      static_cast<int>(cells.cell_of.size()) != n * n || vehicle == goal ||
      cells.cells[cells.cell_of[vehicle]].q != 0) {
    return out;
  }
  const Significance sig(depth, ResolvedWindow(depth, window), vehicle % n, vehicle / n);
  const MeanPyramid pyramid(threat, depth);
  Workspace ws;
  std::vector<PlanNode> plan;
  const bool found = SearchCellGraph(cells, sig, pyramid, vehicle, layer, waited, goal,
                                     threat.rows(), options, scale, ws, &plan, &out.cost,
                                     &out.expanded);
  out.status = found ? PlannerStatus::kExactSolution : PlannerStatus::kNoPathInWindow;
  if (!found) out.cost = 0.0;
  for (const PlanNode& node : plan) {
    out.cells.push_back(node.cell);
    out.layers.push_back(node.layer);
  }
  return out;
}

}  // namespace ipas::planning
