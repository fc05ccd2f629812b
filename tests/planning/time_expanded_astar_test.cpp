// A* with either heuristic (time_expanded_astar.cc, and for duration-dependent waiting
// time_expanded_durations.cc) returns the dynamic programme's optimum, on random instances and
// on a study field, where it expands fewer states.
#include "planning/time_expanded.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <Eigen/Core>

#include "field/grid.h"
#include "field/moving_peaks.h"
#include "util/rng.h"
#include "time_expanded_testing.h"

namespace ipas::planning {
namespace {

using namespace time_expanded_testing;

TEST(TimeExpandedPlanner, AStarWithEitherHeuristicReturnsTheDynamicProgrammeCost) {
  util::Rng rng(13);
  int solved = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n_r = 3 + static_cast<int>(rng.Below(6));
    const int min_layers = 2 * (n_r - 1) + 1;
    const int n_layers = min_layers + static_cast<int>(rng.Below(2 * min_layers));
    Instance in;
    MakeInstance(&in, n_r, n_layers, trial % kPolicies, rng);
    in.problem.allow_wait = trial % 5 != 0;
    const TimeExpandedProblem& p = in.problem;
    const TimedPath dp = PlanTimeExpanded(p, TimedPlanner::kDynamicProgramme);
    ASSERT_EQ(dp.status, PlannerStatus::kExactSolution);
    ++solved;
    for (TimedPlanner planner : {TimedPlanner::kAStar, TimedPlanner::kAStarEuclidean}) {
      const TimedPath r = PlanTimeExpanded(p, planner);
      const std::string what = "trial " + std::to_string(trial) + " " +
                               PolicyName(trial % kPolicies) + " planner " +
                               std::to_string(int(planner));
      ExpectWellFormed(p, r, what);
      EXPECT_NEAR(r.cost, dp.cost, kCostTol) << what;
    }
  }
  EXPECT_EQ(solved, 300);
}

TEST(TimeExpandedPlanner, AStarReturnsTheDynamicProgrammeCostOnTheStudyField) {
  // One Sec. 6.2.1 instance at full size: 40 x 40 grid, 196 layers.
  field::Grid grid(40, -10.0, 10.0);
  const int n_layers = static_cast<int>(std::floor(100.0 / grid.delta() + 1e-9)) + 1;
  ASSERT_EQ(n_layers, 196);
  Eigen::MatrixXd c = field::MovingPeaksField::RandomReleasedStudy(20, -10.0, 10.0, 100.0, 5)
                          .Sample(grid, 0.0, grid.delta(), n_layers);
  field::RescaleTo(c, 0.05, 1.0);
  TimeExpandedProblem p;
  p.grid = &grid;
  p.threat = &c;
  p.start = 0;
  p.goal = grid.size() - 1;
  p.alpha_m = 0.3;
  p.wait.alpha_w = 0.05;
  const TimedPath dp = PlanTimeExpanded(p, TimedPlanner::kDynamicProgramme);
  ExpectWellFormed(p, dp, "dp");
  for (TimedPlanner planner : {TimedPlanner::kAStar, TimedPlanner::kAStarEuclidean}) {
    const TimedPath r = PlanTimeExpanded(p, planner);
    ExpectWellFormed(p, r, "astar");
    EXPECT_NEAR(r.cost, dp.cost, kCostTol);
    EXPECT_LT(r.expanded, dp.expanded);
  }
}

}  // namespace
}  // namespace ipas::planning
