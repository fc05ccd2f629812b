// The cell decomposition (4.7) around the vehicle (multires_decomposition.cc), and the
// approximation on its cells against the literal transform-zero-inverse one.
#include "planning/multires.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdlib>
#include <set>
#include <vector>

#include <Eigen/Core>

#include "util/rng.h"
#include "multires_testing.h"

namespace ipas::planning {
namespace {

using namespace multires_testing;

// Fine vertices inside the kept level-1 blocks, computed from (4.6) directly.
bool InFinestWindow(int depth, int rho1, int vehicle, int v) {
  const int n = 1 << depth;
  return std::abs((v % n) / 2 - (vehicle % n) / 2) <= rho1 &&
         std::abs((v / n) / 2 - (vehicle / n) / 2) <= rho1;
}

void ExpectValidDecomposition(const CellDecomposition& dc, int depth, int rho1, int vehicle) {
  const int n = 1 << depth;
  std::vector<int> covered(n * n, 0);
  for (std::size_t i = 0; i < dc.cells.size(); ++i) {
    const MultiresCell& c = dc.cells[i];
    ASSERT_GE(c.q, 0);
    ASSERT_LE(c.q, depth);
    const int s = 1 << c.q;
    EXPECT_EQ(c.size(), s * s);  // a power of 4
    ASSERT_LE((c.k + 1) * s, n);
    ASSERT_LE((c.l + 1) * s, n);
    for (int r = c.l * s; r < (c.l + 1) * s; ++r)
      for (int col = c.k * s; col < (c.k + 1) * s; ++col) {
        ++covered[r * n + col];
        EXPECT_EQ(dc.cell_of[r * n + col], static_cast<int>(i));
      }
  }
  for (int v = 0; v < n * n; ++v) {
    EXPECT_EQ(covered[v], 1) << "fine vertex " << v;
    const bool single = dc.cells[dc.cell_of[v]].q == 0;
    EXPECT_EQ(single, InFinestWindow(depth, rho1, vehicle, v)) << "fine vertex " << v;
  }
  // (4.7) adjacency against every fine edge.
  std::vector<std::set<int>> adj(dc.cells.size());
  for (int v = 0; v < n * n; ++v) {
    const int c = v % n, r = v / n;
    if (c + 1 < n && dc.cell_of[v] != dc.cell_of[v + 1]) {
      adj[dc.cell_of[v]].insert(dc.cell_of[v + 1]);
      adj[dc.cell_of[v + 1]].insert(dc.cell_of[v]);
    }
    if (r + 1 < n && dc.cell_of[v] != dc.cell_of[v + n]) {
      adj[dc.cell_of[v]].insert(dc.cell_of[v + n]);
      adj[dc.cell_of[v + n]].insert(dc.cell_of[v]);
    }
  }
  for (std::size_t i = 0; i < dc.cells.size(); ++i) {
    EXPECT_EQ(std::vector<int>(adj[i].begin(), adj[i].end()), dc.neighbours[i]) << "cell " << i;
  }
}

TEST(MultiresCellDecomposition, PartitionsTheGridWithSingleCellsExactlyInTheFinestWindow) {
  for (int depth : {2, 3, 5}) {
    const int n = 1 << depth;
    for (int vehicle : {0, n * n - 1, (n / 2) * n + n / 2, 3 * n / 4 * n + 1, n - 1}) {
      for (const std::vector<int>& window :
           {std::vector<int>{}, std::vector<int>(depth, 0), std::vector<int>(depth, 2)}) {
        const CellDecomposition dc = DecomposeAroundVehicle(depth, window, vehicle);
        const int rho1 = window.empty() ? 1 : window[0];
        ExpectValidDecomposition(dc, depth, rho1, vehicle);
        EXPECT_EQ(dc.cells[dc.cell_of[vehicle]].q, 0);
      }
    }
  }
}

TEST(MultiresCellDecomposition, DefaultWindowAtTheCentreOfA32GridHas97Cells) {
  // Hand count with rho = 1 around fine cell (16, 16): 6x6 single cells (level-1 blocks 7..9),
  // 36 - 9 = 27 cells of side 2 and of side 4, then level-4 blocks {0, 1}^2 hold 16 - 9 = 7
  // cells of side 8; the four level-4 blocks cover the grid, so none of side 16.
  const CellDecomposition dc = DecomposeAroundVehicle(5, {}, 16 * 32 + 16);
  std::array<int, 6> per_side{};
  for (const MultiresCell& c : dc.cells) ++per_side[c.q];
  EXPECT_EQ(per_side, (std::array<int, 6>{36, 27, 27, 7, 0, 0}));
}

TEST(MultiresCellDecomposition, WholeGridWindowIsTheUniformGrid) {
  const CellDecomposition dc = DecomposeAroundVehicle(4, WholeGridWindow(4), 37);
  EXPECT_EQ(dc.cells.size(), 256u);
  for (const MultiresCell& c : dc.cells) EXPECT_EQ(c.q, 0);
}

TEST(MultiresApproximation, EqualsTheFieldInTheFinestWindowAndIsConstantOnCells) {
  util::Rng rng(11);
  const int depth = 5, n = 1 << depth;
  for (const std::vector<int>& window :
       {std::vector<int>{}, std::vector<int>{2, 1, 1, 1, 1}, std::vector<int>{3, 0, 0, 1, 0}}) {
    for (int vehicle : {5 * n + 9, 0, n * n - 1}) {
      const Eigen::MatrixXd image = RandomImage(n, rng);
      const Eigen::MatrixXd approx = VehicleCentricApproximation(image, window, vehicle);
      const CellDecomposition dc = DecomposeAroundVehicle(depth, window, vehicle);
      const std::vector<double> fast = CellIntensities(dc, window, vehicle, image);
      const int rho1 = window.empty() ? 1 : window[0];
      const bool nested = window.empty() || window[1] >= (window[0] + 1) / 2;
      for (int v = 0; v < n * n; ++v) {
        const int r = v / n, c = v % n;
        // (c) exact inside the finest window (when every coarser window contains it).
        if (nested && InFinestWindow(depth, rho1, vehicle, v)) {
          EXPECT_NEAR(approx(r, c), image(r, c), kFieldTol) << "vertex " << v;
        }
        // Constant on each cell, and the planner's fast value is that constant.
        EXPECT_NEAR(approx(r, c), fast[dc.cell_of[v]], kFieldTol)
            << "vertex " << v << " window size " << window.size();
      }
    }
  }
}

TEST(MultiresApproximation, CoarseCellsCarryTheBlockMeanForTheDefaultWindow) {
  util::Rng rng(3);
  const int depth = 4, n = 16, vehicle = 2 * n + 13;
  const Eigen::MatrixXd image = RandomImage(n, rng);
  const Eigen::MatrixXd approx = VehicleCentricApproximation(image, {}, vehicle);
  const CellDecomposition dc = DecomposeAroundVehicle(depth, {}, vehicle);
  for (const MultiresCell& cell : dc.cells) {
    const int s = cell.side();
    const double mean = image.block(cell.l * s, cell.k * s, s, s).mean();
    EXPECT_NEAR(approx(cell.l * s, cell.k * s), mean, kFieldTol);
  }
}

}  // namespace
}  // namespace ipas::planning
