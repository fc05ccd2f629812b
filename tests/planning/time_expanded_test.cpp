// PlanTimeExpanded's contract, the same for every planner (no-wait search, the window, invalid
// input, the trivial plan, repeatability, a hand-checked wait), and the waiting-cost policies and
// path cost of time_expanded.cc.
#include "planning/time_expanded.h"

#include <gtest/gtest.h>

#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "field/grid.h"
#include "util/rng.h"
#include "time_expanded_testing.h"

namespace ipas::planning {
namespace {

using namespace time_expanded_testing;

TEST(TimeExpandedPlanner, NoWaitPlansEqualBruteForceEnumerationOfNoWaitPaths) {
  util::Rng rng(12);
  for (int trial = 0; trial < 80; ++trial) {
    Instance in;
    MakeInstance(&in, 3, trial % 2 ? 6 : 5, trial % kPolicies, rng);
    in.problem.allow_wait = false;
    const TimeExpandedProblem& p = in.problem;
    long paths = 0;
    const double brute = BruteForceMinimum(p, BrutePrune::kNone, &paths);
    for (TimedPlanner planner :
         {TimedPlanner::kDynamicProgramme, TimedPlanner::kAStar, TimedPlanner::kAStarEuclidean,
          TimedPlanner::kPrunedStrict, TimedPlanner::kPrunedLoose}) {
      const TimedPath r = PlanTimeExpanded(p, planner);
      const std::string what =
          "trial " + std::to_string(trial) + " planner " + std::to_string(int(planner));
      if (brute == kInf) {
        EXPECT_EQ(r.status, PlannerStatus::kNoPathInWindow) << what;
      } else {
        ExpectWellFormed(p, r, what);
        EXPECT_NEAR(r.cost, brute, kCostTol) << what;
      }
    }
  }
}

TEST(TimeExpandedPlanner, ReportsNoPathInWindowWhenTheGoalIsFartherThanTheLayers) {
  field::Grid grid(5);
  const int steps = grid.ManhattanSteps(0, grid.size() - 1);  // 8
  for (int n_layers : {1, steps - 1, steps, steps + 1}) {
    Eigen::MatrixXd c = Eigen::MatrixXd::Constant(n_layers, grid.size(), 0.5);
    TimeExpandedProblem p;
    p.grid = &grid;
    p.threat = &c;
    p.start = 0;
    p.goal = grid.size() - 1;
    p.alpha_m = 1.0;
    for (bool wait : {true, false}) {
      p.allow_wait = wait;
      for (TimedPlanner planner :
           {TimedPlanner::kDynamicProgramme, TimedPlanner::kAStar, TimedPlanner::kAStarEuclidean,
            TimedPlanner::kPrunedStrict, TimedPlanner::kPrunedLoose}) {
        const TimedPath r = PlanTimeExpanded(p, planner);
        // Arrival at layer `steps` needs steps + 1 layers.
        if (n_layers <= steps) {
          EXPECT_EQ(r.status, PlannerStatus::kNoPathInWindow) << n_layers;
        } else {
          ASSERT_EQ(r.status, PlannerStatus::kExactSolution) << n_layers;
          EXPECT_EQ(r.arrival_layer, steps);
          EXPECT_NEAR(r.cost, steps * 1.5, kCostTol);
        }
      }
    }
  }
}

TEST(TimeExpandedPlanner, RefusesInvalidInput) {
  field::Grid grid(3);
  Eigen::MatrixXd c = Eigen::MatrixXd::Constant(6, grid.size(), 0.5);
  TimeExpandedProblem good;
  good.grid = &grid;
  good.threat = &c;
  good.start = 0;
  good.goal = 8;
  ASSERT_EQ(PlanTimeExpanded(good, TimedPlanner::kDynamicProgramme).status,
            PlannerStatus::kExactSolution);

  Eigen::MatrixXd negative = c, nan = c, wide(6, grid.size() + 1), empty(0, grid.size());
  negative(3, 4) = -1e-6;
  nan(2, 2) = std::numeric_limits<double>::quiet_NaN();
  wide.setConstant(0.5);
  std::vector<std::pair<std::string, TimeExpandedProblem>> bad;
  auto with = [&](const std::string& name, const std::function<void(TimeExpandedProblem&)>& f) {
    TimeExpandedProblem p = good;
    f(p);
    bad.emplace_back(name, p);
  };
  with("null grid", [](TimeExpandedProblem& p) { p.grid = nullptr; });
  with("null threat", [](TimeExpandedProblem& p) { p.threat = nullptr; });
  with("negative threat", [&](TimeExpandedProblem& p) { p.threat = &negative; });
  with("NaN threat", [&](TimeExpandedProblem& p) { p.threat = &nan; });
  with("wrong column count", [&](TimeExpandedProblem& p) { p.threat = &wide; });
  with("no layers", [&](TimeExpandedProblem& p) { p.threat = &empty; });
  with("start off the grid", [](TimeExpandedProblem& p) { p.start = 9; });
  with("negative start", [](TimeExpandedProblem& p) { p.start = -1; });
  with("goal off the grid", [](TimeExpandedProblem& p) { p.goal = 9; });
  with("negative alpha_m", [](TimeExpandedProblem& p) { p.alpha_m = -0.1; });
  with("NaN alpha_w",
       [](TimeExpandedProblem& p) { p.wait.alpha_w = std::numeric_limits<double>::quiet_NaN(); });
  with("location costs of the wrong size", [](TimeExpandedProblem& p) {
    p.wait.kind = WaitCost::Kind::kLocation;
    p.wait.per_vertex = Eigen::VectorXd::Constant(4, 0.1);
  });
  with("time costs of the wrong size", [](TimeExpandedProblem& p) {
    p.wait.kind = WaitCost::Kind::kTime;
    p.wait.per_layer.assign(5, 0.1);
  });
  for (const auto& [name, p] : bad)
    for (TimedPlanner planner :
         {TimedPlanner::kDynamicProgramme, TimedPlanner::kAStar, TimedPlanner::kPrunedLoose})
      EXPECT_EQ(PlanTimeExpanded(p, planner).status, PlannerStatus::kInvalidInput) << name;
}

TEST(TimeExpandedPlanner, StartAtTheGoalIsAnEmptyPathOfZeroCost) {
  field::Grid grid(4);
  Eigen::MatrixXd c = Eigen::MatrixXd::Constant(3, grid.size(), 0.5);
  TimeExpandedProblem p;
  p.grid = &grid;
  p.threat = &c;
  p.start = p.goal = 5;
  const TimedPath r = PlanTimeExpanded(p, TimedPlanner::kAStar);
  ASSERT_EQ(r.status, PlannerStatus::kExactSolution);
  EXPECT_EQ(r.vertices, std::vector<int>{5});
  EXPECT_EQ(r.arrival_layer, 0);
  EXPECT_EQ(r.cost, 0.0);
}

TEST(TimeExpandedPlanner, WaitsWhenPeakFades) {
  // GIVEN a 5 x 5 grid whose middle column is a wall of threat 4 that fades by 1 per layer,
  //   over a background of 0.1, with alpha_m = 0.2 and alpha_w = 0.01
  // WHEN planning from the middle of the left edge to the middle of the right edge
  // THEN the optimal plan waits twice at the start and crosses at layer 4, when the wall is
  //   gone: 2 x 0.11 + 0.3 + 0.2 + 0.3 + 0.3 = 1.32; the best no-wait plan has to oscillate
  //   twice (parity) before crossing at layer 4: 0.3 + 2 x 0.3 + 0.2 + 0.3 + 0.3 = 1.7.
  field::Grid grid(5);
  const int n_layers = 12;
  Eigen::MatrixXd c = Eigen::MatrixXd::Constant(n_layers, grid.size(), 0.1);
  for (int j = 0; j < n_layers; ++j)
    for (int row = 0; row < 5; ++row) c(j, grid.Vertex(2, row)) = std::max(0.0, 4.0 - 1.0 * j);
  TimeExpandedProblem p;
  p.grid = &grid;
  p.threat = &c;
  p.start = grid.Vertex(0, 2);
  p.goal = grid.Vertex(4, 2);
  p.alpha_m = 0.2;
  p.wait.alpha_w = 0.01;
  for (TimedPlanner planner : {TimedPlanner::kDynamicProgramme, TimedPlanner::kAStar}) {
    const TimedPath w = PlanTimeExpanded(p, planner);
    ExpectWellFormed(p, w, "waiting");
    EXPECT_NEAR(w.cost, 1.32, kCostTol);
    EXPECT_EQ(w.waits, 2);
    int crossing = -1;
    for (int j = 0; j <= w.arrival_layer; ++j)
      if (grid.Col(w.vertices[j]) == 2) crossing = j;
    EXPECT_EQ(crossing, 4);
  }
  p.allow_wait = false;
  const TimedPath nw = PlanTimeExpanded(p, TimedPlanner::kAStar);
  ExpectWellFormed(p, nw, "no-wait");
  EXPECT_NEAR(nw.cost, 1.7, kCostTol);
}

TEST(TimeExpandedPlanner, RepeatedPlansAreIdentical) {
  util::Rng rng(16);
  Instance in;
  MakeInstance(&in, 8, 30, 0, rng);
  for (TimedPlanner planner :
       {TimedPlanner::kDynamicProgramme, TimedPlanner::kAStar, TimedPlanner::kPrunedLoose}) {
    const TimedPath a = PlanTimeExpanded(in.problem, planner);
    const TimedPath b = PlanTimeExpanded(in.problem, planner);
    EXPECT_EQ(a.vertices, b.vertices);
    EXPECT_EQ(a.cost, b.cost);
    EXPECT_EQ(a.expanded, b.expanded);
  }
}

TEST(TimedPathCost, EqualsHandSumsOfEdgeCosts) {
  field::Grid grid(2);  // vertices 0 (0,0), 1 (1,0), 2 (0,1), 3 (1,1)
  Eigen::MatrixXd c(4, 4);
  c << 0.1, 0.2, 0.3, 0.4,  //
      1.1, 1.2, 1.3, 1.4,   //
      2.1, 2.2, 2.3, 2.4,   //
      3.1, 3.2, 3.3, 3.4;
  TimeExpandedProblem p;
  p.grid = &grid;
  p.threat = &c;
  p.alpha_m = 0.7;
  p.wait.alpha_w = 0.05;
  // wait at 0, move to 1, move to 3: (1.1 + 0.05) + (2.2 + 0.7) + (3.4 + 0.7)
  EXPECT_NEAR(TimedPathCost(p, {0, 0, 1, 3}), 8.15, kCostTol);
  EXPECT_NEAR(TimedPathCost(p, {0}), 0.0, kCostTol);
  // duration-dependent, convex: two waits cost alpha_w * 1 and alpha_w * 4
  p.wait.kind = WaitCost::Kind::kDuration;
  p.wait.shape = WaitCost::Shape::kConvex;
  EXPECT_NEAR(TimedPathCost(p, {0, 0, 0, 2}), (1.1 + 0.05) + (2.1 + 0.2) + (3.3 + 0.7), kCostTol);
  // the count restarts after a move: waits at 1 then 0 both cost alpha_w * 1
  EXPECT_NEAR(TimedPathCost(p, {0, 1, 1, 0}), (1.2 + 0.7) + (2.2 + 0.05) + (3.1 + 0.7), kCostTol);
  EXPECT_EQ(TimedPathCost(p, {0, 3}), kInf);           // a diagonal jump
  EXPECT_EQ(TimedPathCost(p, {0, 1, 0, 1, 0}), kInf);  // more positions than layers
  EXPECT_EQ(TimedPathCost(p, {0, 4}), kInf);           // off the grid
}

TEST(WaitCost, PoliciesFollowFigure31) {
  WaitCost w;
  w.alpha_w = 0.2;
  EXPECT_EQ(w.Cost(3, 4, 7), 0.2);
  w.kind = WaitCost::Kind::kDuration;
  w.shape = WaitCost::Shape::kLinear;
  EXPECT_NEAR(w.Cost(0, 0, 3), 0.6, kCostTol);
  w.shape = WaitCost::Shape::kConcave;
  EXPECT_NEAR(w.Cost(0, 0, 4), 0.4, kCostTol);
  w.shape = WaitCost::Shape::kConvex;
  EXPECT_NEAR(w.Cost(0, 0, 3), 1.8, kCostTol);
  w.kind = WaitCost::Kind::kLocation;
  w.per_vertex = Eigen::Vector3d(0.1, 0.2, 0.3);
  EXPECT_EQ(w.Cost(2, 9, 1), 0.3);
  w.kind = WaitCost::Kind::kTime;
  w.per_layer = {0.5, 0.6, 0.7};
  EXPECT_EQ(w.Cost(0, 1, 1), 0.6);
}

}  // namespace
}  // namespace ipas::planning
