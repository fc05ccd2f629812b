// The cell decomposition Omega^mr of (4.7) around the vehicle, and the value of the
// vehicle-centric approximation on its cells, computed from block means of the threat.
#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "planning/multires.h"
#include "planning/multires_internal.h"

namespace ipas::planning {
namespace multires_detail {

void CellSeries(const MeanPyramid& pyramid, const Significance& sig, const MultiresCell& cell,
                long from, long to, double* out) {
  const double* own = pyramid.Column(cell.q, cell.k, cell.l);
  for (long j = from; j < to; ++j) out[j - from] = own[j];
  for (int q = cell.q + 1; q <= sig.depth(); ++q) {
    const int ak = cell.k >> (q - cell.q), al = cell.l >> (q - cell.q);
    if (sig.Kept(q, ak, al)) continue;
    const int ck = cell.k >> (q - 1 - cell.q), cl = cell.l >> (q - 1 - cell.q);
    const double* parent = pyramid.Column(q, ak, al);
    const double* child = pyramid.Column(q - 1, ck, cl);
    for (long j = from; j < to; ++j) out[j - from] -= child[j] - parent[j];
  }
}

CellDecomposition Decompose(const Significance& sig) {
  const int depth = sig.depth();
  const int n = 1 << depth;
  CellDecomposition dc;
  dc.depth = depth;
  // Depth-first from the root; a block is split iff a kept detail lies inside it.
  std::vector<MultiresCell> stack{{depth, 0, 0}};
  while (!stack.empty()) {
    const MultiresCell b = stack.back();
    stack.pop_back();
    if (b.q > 0 && sig.SubtreeHasKept(b.q, b.k, b.l)) {
      for (int i = 3; i >= 0; --i) {
        stack.push_back({b.q - 1, 2 * b.k + (i & 1), 2 * b.l + (i >> 1)});
      }
    } else {
      dc.cells.push_back(b);
    }
  }
  dc.cell_of.assign(static_cast<std::size_t>(n) * n, -1);
  for (int c = 0; c < static_cast<int>(dc.cells.size()); ++c) {
    const MultiresCell& b = dc.cells[c];
    const int s = b.side();
    for (int r = b.l * s; r < (b.l + 1) * s; ++r) {
      for (int col = b.k * s; col < (b.k + 1) * s; ++col) dc.cell_of[r * n + col] = c;
    }
  }
  // (4.7): look across each cell's boundary.
  dc.neighbours.resize(dc.cells.size());
  for (int c = 0; c < static_cast<int>(dc.cells.size()); ++c) {
    const MultiresCell& b = dc.cells[c];
    const int s = b.side(), c0 = b.k * s, r0 = b.l * s;
    std::vector<int>& nb = dc.neighbours[c];
    for (int i = 0; i < s; ++i) {
      if (c0 > 0) nb.push_back(dc.cell_of[(r0 + i) * n + c0 - 1]);
      if (c0 + s < n) nb.push_back(dc.cell_of[(r0 + i) * n + c0 + s]);
      if (r0 > 0) nb.push_back(dc.cell_of[(r0 - 1) * n + c0 + i]);
      if (r0 + s < n) nb.push_back(dc.cell_of[(r0 + s) * n + c0 + i]);
    }
    std::sort(nb.begin(), nb.end());
    nb.erase(std::unique(nb.begin(), nb.end()), nb.end());
  }
  return dc;
}

}  // namespace multires_detail

using multires_detail::CellSeries;
using multires_detail::Decompose;
using multires_detail::MeanPyramid;
using multires_detail::Significance;

std::vector<int> ResolvedWindow(int depth, const std::vector<int>& window) {
  if (depth < 1) throw std::invalid_argument("multires: depth must be >= 1, got " +
                                             std::to_string(depth));
  if (window.empty()) return std::vector<int>(depth, 1);
  if (static_cast<int>(window.size()) != depth) {
    throw std::invalid_argument("multires: window must list rho(q) for q = 1.." +
                                std::to_string(depth) + ", got " +
                                std::to_string(window.size()) + " values");
  }
  for (std::size_t i = 0; i < window.size(); ++i) {
    if (window[i] < 0) {
      throw std::invalid_argument("multires: window[" + std::to_string(i) +
                                  "] must be >= 0, got " + std::to_string(window[i]));
    }
  }
  return window;
}

CellDecomposition DecomposeAroundVehicle(int depth, const std::vector<int>& window,
                                         int vehicle) {
  std::vector<int> rho = ResolvedWindow(depth, window);
  const int n = 1 << depth;
  if (vehicle < 0 || vehicle >= n * n) {
    throw std::invalid_argument("DecomposeAroundVehicle: vehicle " + std::to_string(vehicle) +
                                " off the " + std::to_string(n) + " x " + std::to_string(n) +
                                " grid");
  }
  return Decompose(Significance(depth, std::move(rho), vehicle % n, vehicle / n));
}

std::vector<double> CellIntensities(const CellDecomposition& cells,
                                    const std::vector<int>& window, int vehicle,
                                    const Eigen::MatrixXd& image) {
  const int depth = cells.depth;
  const int n = 1 << depth;
  if (image.rows() != n || image.cols() != n) {
    throw std::invalid_argument("CellIntensities: image must be " + std::to_string(n) + " x " +
                                std::to_string(n));
  }
  const Significance sig(depth, ResolvedWindow(depth, window), vehicle % n, vehicle / n);
  Eigen::MatrixXd row(1, n * n);  // one layer, column = fine vertex
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) row(0, r * n + c) = image(r, c);
  }
  const MeanPyramid pyramid(row, depth);
  std::vector<double> out(cells.cells.size());
  for (std::size_t i = 0; i < cells.cells.size(); ++i) {
    CellSeries(pyramid, sig, cells.cells[i], 0, 1, &out[i]);
  }
  return out;
}

}  // namespace ipas::planning
