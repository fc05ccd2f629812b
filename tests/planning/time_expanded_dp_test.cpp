// The exact dynamic programme (time_expanded_dp.cc, and for duration-dependent waiting
// time_expanded_durations.cc) against brute-force enumeration, for every waiting policy.
#include "planning/time_expanded.h"

#include <gtest/gtest.h>

#include <string>

#include "util/rng.h"
#include "time_expanded_testing.h"

namespace ipas::planning {
namespace {

using namespace time_expanded_testing;

TEST(TimeExpandedPlanner, DynamicProgrammeEqualsBruteForceEnumerationForEveryWaitingPolicy) {
  util::Rng rng(11);
  int with_path = 0, without_path = 0, waiting_helped = 0;
  for (int policy = 0; policy < kPolicies; ++policy) {
    for (int trial = 0; trial < 40; ++trial) {
      Instance in;
      MakeInstance(&in, 3, 4 + trial % 3, policy, rng, /*fading=*/trial % 2 == 1);
      const TimeExpandedProblem& p = in.problem;
      long paths = 0;
      const double brute = BruteForceMinimum(p, BrutePrune::kNone, &paths);
      const TimedPath r = PlanTimeExpanded(p, TimedPlanner::kDynamicProgramme);
      const std::string what = std::string(PolicyName(policy)) + " trial " + std::to_string(trial);
      if (brute == kInf) {
        EXPECT_EQ(r.status, PlannerStatus::kNoPathInWindow) << what;
        ++without_path;
        continue;
      }
      ++with_path;
      ExpectWellFormed(p, r, what);
      EXPECT_NEAR(r.cost, brute, kCostTol) << what << " (" << paths << " paths enumerated)";
      TimeExpandedProblem nw = p;
      nw.allow_wait = false;
      long nw_paths = 0;
      waiting_helped += BruteForceMinimum(nw, BrutePrune::kNone, &nw_paths) > brute + kCostTol;
    }
  }
  EXPECT_GT(with_path, 150);
  EXPECT_GT(without_path, 0);     // some corners are more steps apart than the window allows
  EXPECT_GT(waiting_helped, 20);  // the instances exercise the waiting edges
}

}  // namespace
}  // namespace ipas::planning
