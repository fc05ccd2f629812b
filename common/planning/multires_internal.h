// Internals of the multiresolution planner, shared by its implementation files (multires*.cc)
// and by no other code: the significant set (4.6) around the vehicle, the block means of the
// threat, the decomposition, and one search of the cell graph x time.
#pragma once

#include <cstdlib>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "planning/multires.h"

namespace ipas::planning::multires_detail {

// The significant set (4.6) around the vehicle: kept(q, k, l) for the details of level m = -q.
class Significance {
 public:
  Significance(int depth, std::vector<int> rho, int col0, int row0)
      : depth_(depth), rho_(std::move(rho)), kc_(depth + 1), kr_(depth + 1) {
    for (int q = 0; q <= depth; ++q) {
      kc_[q] = col0 >> q;  // floor(2^m x0), x0 in fine-cell units
      kr_[q] = row0 >> q;
    }
  }

  int depth() const { return depth_; }

  bool Kept(int q, int k, int l) const {
    return q >= 1 && std::abs(k - kc_[q]) <= rho_[q - 1] && std::abs(l - kr_[q]) <= rho_[q - 1];
  }

  // Some kept detail has its support inside block (q, k, l) (the block's own included).
  bool SubtreeHasKept(int q, int k, int l) const {
    for (int qq = q; qq >= 1; --qq) {
      const int shift = q - qq;
      const int lo_k = k << shift, hi_k = ((k + 1) << shift) - 1;
      const int lo_l = l << shift, hi_l = ((l + 1) << shift) - 1;
      const int r = rho_[qq - 1];
      if (lo_k <= kc_[qq] + r && hi_k >= kc_[qq] - r && lo_l <= kr_[qq] + r &&
          hi_l >= kr_[qq] - r) {
        return true;
      }
    }
    return false;
  }

  // The decomposition depends on the vehicle only through these keys.
  std::vector<int> Keys() const {
    std::vector<int> keys(kc_.begin() + 1, kc_.end());
    keys.insert(keys.end(), kr_.begin() + 1, kr_.end());
    return keys;
  }

 private:
  int depth_;
  std::vector<int> rho_;
  std::vector<int> kc_, kr_;
};

// Block means of threat(j, .) over every dyadic block, for every layer: level q is an
// n_layers x (n >> q)^2 matrix whose column l * (n >> q) + k holds the means of block (k, l)
// over the layers (contiguous). Level 0 is the threat itself (column = fine vertex).
class MeanPyramid {
 public:
  MeanPyramid(const Eigen::MatrixXd& threat, int depth)
      : threat_(threat), depth_(depth), levels_(depth + 1) {
    const long n_layers = threat.rows();
    for (int q = 1; q <= depth; ++q) {
      const int nb = 1 << (depth - q);
      Eigen::MatrixXd& level = levels_[q];
      level.resize(n_layers, static_cast<long>(nb) * nb);
      for (int l = 0; l < nb; ++l) {
        for (int k = 0; k < nb; ++k) {
          auto child = [&](int dk, int dl) { return Column(q - 1, 2 * k + dk, 2 * l + dl); };
          const double* a = child(0, 0);
          const double* b = child(1, 0);
          const double* c = child(0, 1);
          const double* d = child(1, 1);
          double* out = level.col(static_cast<long>(l) * nb + k).data();
          for (long j = 0; j < n_layers; ++j) out[j] = 0.25 * ((a[j] + b[j]) + (c[j] + d[j]));
        }
      }
    }
  }

  const double* Column(int q, int k, int l) const {
    const long nb = 1L << (depth_ - q);
    const Eigen::MatrixXd& m = q == 0 ? threat_ : levels_[q];
    return m.col(l * nb + k).data();
  }

 private:
  const Eigen::MatrixXd& threat_;
  int depth_;
  std::vector<Eigen::MatrixXd> levels_;
};

// Defined in multires_decomposition.cc.

// c_bar on `cell` for layers [from, to): the cell's block mean, minus (child mean - block
// mean) for every coarser block whose details are not kept. Telescoping from the root, the
// approximation on a leaf is mean(root) + sum over kept ancestors S of (mean(child of S) -
// mean(S)), which is this expression; with every ancestor kept it is the block mean itself.
void CellSeries(const MeanPyramid& pyramid, const Significance& sig, const MultiresCell& cell,
                long from, long to, double* out);

// Omega^mr for the significant set sig (see DecomposeAroundVehicle).
CellDecomposition Decompose(const Significance& sig);

// Defined in multires_cell_graph.cc.

struct PlanNode {
  int cell;
  int layer;  // absolute layer at which the vehicle is in `cell` (arrival or after a wait)
};

// Buffers reused across the receding-horizon searches.
struct Workspace {
  std::vector<double> series;   // c_bar(cell, j0 + r), r = 0..R-1
  std::vector<double> prefix;   // sum_{r' = 1..r} c_bar(cell, j0 + r')
  std::vector<double> arrive;   // best cost of entering cell at r (or starting there)
  std::vector<double> present;  // best cost of being in cell at r (after waiting, if any)
  std::vector<int> arrive_from_cell, arrive_from_r, present_from_r;
};

// Exact search of the cell graph x time from (vehicle cell, j0) to the goal's cell by the last
// layer. Every edge advances time (a wait by 1 layer, entering a cell of side s by s layers), so
// the product graph is a DAG and a layer-by-layer sweep is Dijkstra's result without a heap.
bool SearchCellGraph(const CellDecomposition& dc, const Significance& sig,
                     const MeanPyramid& pyramid, int vehicle, int j0, int waited0, int goal,
                     long n_layers, const MultiresOptions& options, CellCostScale scale,
                     Workspace& ws, std::vector<PlanNode>* plan, double* plan_cost,
                     long* expanded);

}  // namespace ipas::planning::multires_detail
