// The local no-wait pruning (3.9) (time_expanded_pruning.cc): both rules against brute force over
// the pruned graph, and the loss against the optimum that they trade for speed.
#include "planning/time_expanded.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <utility>

#include "util/rng.h"
#include "time_expanded_testing.h"

namespace ipas::planning {
namespace {

using namespace time_expanded_testing;

TEST(TimeExpandedPlanner, PrunedPlansEqualBruteForceOverThePrunedGraph) {
  // The loose and strict rules of (3.9), enumerated independently on tiny instances.
  util::Rng rng(14);
  for (int trial = 0; trial < 120; ++trial) {
    Instance in;
    MakeInstance(&in, 3, 6, trial % kPolicies, rng, /*fading=*/trial % 2 == 1);
    const TimeExpandedProblem& p = in.problem;
    for (auto [planner, rule] : {std::pair{TimedPlanner::kPrunedStrict, BrutePrune::kStrict},
                                 std::pair{TimedPlanner::kPrunedLoose, BrutePrune::kLoose}}) {
      long paths = 0;
      const double brute = BruteForceMinimum(p, rule, &paths);
      const TimedPath r = PlanTimeExpanded(p, planner);
      const std::string what = "trial " + std::to_string(trial) + " planner " +
                               std::to_string(int(planner)) + " " + PolicyName(trial % kPolicies);
      if (brute == kInf) {
        EXPECT_EQ(r.status, PlannerStatus::kNoPathInWindow) << what;
      } else {
        ExpectWellFormed(p, r, what);
        EXPECT_NEAR(r.cost, brute, kCostTol) << what;
      }
    }
  }
}

TEST(TimeExpandedPlanner, PruningNeverBeatsTheOptimumAndLosesItOnSomeInstances) {
  util::Rng rng(15);
  int strict_optimal = 0, strict_lost = 0, loose_optimal = 0, loose_lost = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Instance in;
    MakeInstance(&in, 5, 16, trial % kPolicies, rng, /*fading=*/trial % 2 == 1);
    TimeExpandedProblem& p = in.problem;
    p.start = 0;
    p.goal = in.grid->size() - 1;
    const double optimum = PlanTimeExpanded(p, TimedPlanner::kDynamicProgramme).cost;
    const TimedPath strict = PlanTimeExpanded(p, TimedPlanner::kPrunedStrict);
    const TimedPath loose = PlanTimeExpanded(p, TimedPlanner::kPrunedLoose);
    TimeExpandedProblem nw = p;
    nw.allow_wait = false;
    const double no_wait = PlanTimeExpanded(nw, TimedPlanner::kDynamicProgramme).cost;
    ExpectWellFormed(p, strict, "strict");
    ExpectWellFormed(p, loose, "loose");
    // Strict prunes a subset of the loose rule's wait edges, and neither prunes moves:
    // J* <= J_strict <= J_loose <= J_nw.
    EXPECT_GE(strict.cost, optimum - kCostTol) << trial;
    EXPECT_GE(loose.cost, strict.cost - kCostTol) << trial;
    EXPECT_LE(loose.cost, no_wait + kCostTol) << trial;
    if (no_wait > optimum + kCostTol) {  // waiting pays here: can the pruned search find it?
      (strict.cost > optimum + kCostTol ? strict_lost : strict_optimal)++;
      (loose.cost > optimum + kCostTol ? loose_lost : loose_optimal)++;
    }
  }
  std::printf("waiting pays on %d instances: strict finds %d, loses %d; loose finds %d, loses %d\n",
              strict_optimal + strict_lost, strict_optimal, strict_lost, loose_optimal, loose_lost);
  EXPECT_GT(strict_optimal, 0);
  EXPECT_GT(strict_lost, 0);
  EXPECT_GT(loose_optimal, 0);
  EXPECT_GT(loose_lost, 0);
}

}  // namespace
}  // namespace ipas::planning
