// One search of the cell graph x time (multires_cell_graph.cc) on a hand-checked two-level
// decomposition: the (4.8) edge costs, the window, and the executed wait count.
#include "planning/multires.h"

#include <gtest/gtest.h>

#include <vector>

#include <Eigen/Core>
#include "multires_testing.h"

namespace ipas::planning {
namespace {

using namespace multires_testing;

// D = 2, window rho = 0: around fine vertex 0 the cells are the four single cells of block
// (0, 0) and the three 2x2 blocks (1, 0), (0, 1), (1, 1); the goal 15 lies in block (1, 1).
class MultiresTwoLevelCellGraph : public ::testing::Test {
 protected:
  const std::vector<int> window{0, 0};
  const CellDecomposition dc = DecomposeAroundVehicle(2, window, 0);
  MultiresOptions options;
  void SetUp() override {
    options.depth = 2;
    options.alpha_m = 0.1;
  }
  int CellOf(int col, int row) const { return dc.cell_of[row * 4 + col]; }
};

TEST_F(MultiresTwoLevelCellGraph, EdgeCostsAverageTheCellOverItsTraversalLayers) {
  // GIVEN c(j, v) = 0.1 j + 0.01 col(v).
  Eigen::MatrixXd threat(6, 16);
  for (int j = 0; j < 6; ++j)
    for (int v = 0; v < 16; ++v) threat(j, v) = 0.1 * j + 0.01 * (v % 4);
  ASSERT_EQ(dc.cells.size(), 7u);
  // WHEN planning from vertex 0 at layer 0 to vertex 15
  const CellGraphPlan plan = PlanCellGraph(dc, window, threat, 0, 0, 0, 15, options);
  // THEN the plan is single (0, 1) at layer 1, block (0, 1) over layers 2-3, block (1, 1) over
  // layers 4-5, costing (0.1 + 0.1) + 4 (0.25 + 0.005 + 0.1) + 4 (0.45 + 0.025 + 0.1) = 3.92;
  // through single (1, 0) and block (1, 0) it would cost 0.21 + 1.5 + 2.3 = 4.01.
  ASSERT_EQ(plan.status, PlannerStatus::kExactSolution);
  EXPECT_EQ(plan.cells, (std::vector<int>{CellOf(0, 0), CellOf(0, 1), CellOf(0, 2), CellOf(2, 2)}));
  EXPECT_EQ(plan.layers, (std::vector<int>{0, 1, 3, 5}));
  EXPECT_NEAR(plan.cost, 3.92, kCostTol);
  // With the side-length scale the coarse cells weigh 2 instead of 4: 0.2 + 0.71 + 1.15.
  const CellGraphPlan side =
      PlanCellGraph(dc, window, threat, 0, 0, 0, 15, options, CellCostScale::kSideLength);
  EXPECT_NEAR(side.cost, 2.06, kCostTol);
}

TEST_F(MultiresTwoLevelCellGraph, FindsNoPathWhenTheCellTimesExceedTheWindow) {
  const Eigen::MatrixXd threat = Eigen::MatrixXd::Constant(5, 16, 0.3);  // layers 0..4 < 5
  EXPECT_EQ(PlanCellGraph(dc, window, threat, 0, 0, 0, 15, options).status,
            PlannerStatus::kNoPathInWindow);
}

TEST_F(MultiresTwoLevelCellGraph, WaitingCostContinuesTheExecutedWaitCount) {
  // GIVEN every vertex but the start flares at layer 1 only, and a linear duration wait cost.
  Eigen::MatrixXd threat = Eigen::MatrixXd::Zero(8, 16);
  for (int v = 1; v < 16; ++v) threat(1, v) = 1.0;
  options.wait = ToWaitCost(WaitModel{true, 0.3});
  // WHEN the vehicle has not waited yet, waiting one layer costs 0.3 and saves 1.0:
  // 0.3 + 0.1 + 4 (0.1) + 4 (0.1) = 1.2 against going now, 1.1 + 0.4 + 0.4 = 1.9.
  const CellGraphPlan fresh = PlanCellGraph(dc, window, threat, 0, 0, 0, 15, options);
  ASSERT_EQ(fresh.status, PlannerStatus::kExactSolution);
  EXPECT_NEAR(fresh.cost, 1.2, kCostTol);
  EXPECT_EQ(fresh.cells[1], fresh.cells[0]);
  // WHEN it has already waited 3 layers, the next wait is the 4th and costs 1.2: it goes.
  const CellGraphPlan tired = PlanCellGraph(dc, window, threat, 0, 0, 3, 15, options);
  ASSERT_EQ(tired.status, PlannerStatus::kExactSolution);
  EXPECT_NEAR(tired.cost, 1.9, kCostTol);
  EXPECT_NE(tired.cells[1], tired.cells[0]);
}

}  // namespace
}  // namespace ipas::planning
