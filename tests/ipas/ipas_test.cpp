#include "mission/inproc_engine.h"
#include "ipas/ipas.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "config/scenario.h"
#include "ipas/mission.h"
#include "util/rng.h"

namespace ipas {
namespace {

constexpr double kCostTol = 1e-9;

StaticProblem MakeTestProblem(int n_p, int n_r = 20) {
  field::BasisOptions bo;
  bo.n_p = n_p;
  field::Grid grid(n_r);
  field::BasisSet basis(bo, -1, 1);
  return StaticProblem(grid, basis, 0, grid.size() - 1, 1.0, bo.noise_std);
}

TEST(Reconfiguration, MinimalCoverAndLMatchTheirDefinitions) {
  const StaticProblem pb = MakeTestProblem(36);
  util::Rng rng(9);
  estimation::StaticEstimator est(36, 1000.0, estimation::UpdateForm::kInformation);
  for (int n = 0; n < 36; n += 3) est.Identify(n);
  // A staircase path from corner to corner.
  std::vector<int> path = {0};
  int v = 0;
  while (v != pb.goal) {
    const bool right = pb.grid.Col(v) < pb.grid.n_r() - 1 && (rng.Uniform() < 0.5 || pb.grid.Row(v) == pb.grid.n_r() - 1);
    v += right ? 1 : pb.grid.n_r();
    path.push_back(v);
  }
  // (2.10) by the definition: some path vertex within 3 sqrt(nu_n) of the centre.
  std::vector<int> k_ref;
  for (int n = 0; n < 36; ++n) {
    const double rad = 3.0 * std::sqrt(pb.basis.nu(n));
    for (int u : path)
      if ((pb.grid.Position(u) - pb.basis.centre(n)).norm() <= rad + 1e-12) {
        k_ref.push_back(n);
        break;
      }
  }
  EXPECT_EQ(MinimalCover(pb, path), k_ref);
  std::vector<int> unident;
  for (int n : k_ref)
    if (n % 3 != 0) unident.push_back(n);
  ASSERT_FALSE(unident.empty());
  // (2.11) with N_S large: L = K minus I.
  EXPECT_EQ(ReconfigurationBases(pb, path, est, 1000), unident);
  // Trimmed to N_S = 2: the two with the smallest centre-to-grid distance (ties by index).
  std::vector<std::pair<double, int>> keyed;
  for (int m : unident) {
    double best = 1e9;
    for (int u = 0; u < pb.grid.size(); ++u)
      best = std::min(best, (pb.grid.Position(u) - pb.basis.centre(m)).norm());
    keyed.emplace_back(best, m);
  }
  std::stable_sort(keyed.begin(), keyed.end(), [](auto& a, auto& b) { return a.first < b.first - 1e-12; });
  const std::vector<int> l2 = ReconfigurationBases(pb, path, est, 2);
  ASSERT_EQ(l2.size(), 2u);
  EXPECT_EQ(l2[0], keyed[0].second);
  EXPECT_EQ(l2[1], keyed[1].second);
  // Everything identified: L falls back to K.
  for (int n = 0; n < 36; ++n) est.Identify(n);
  EXPECT_EQ(ReconfigurationBases(pb, path, est, 1000), k_ref);
}

// Prop. 1 (termination) and Theorem 1 (near-optimality at termination) on seeded instances.
TEST(Ipas, TerminatesAndMeetsTheoremOneBoundOnSeededFields) {
  int instances = 0, within = 0;
  for (int n_p : {9, 16, 25, 36}) {
    const StaticProblem pb = MakeTestProblem(n_p);
    for (int n_s : {3, 10}) {
      for (int rep = 0; rep < 10; ++rep) {
        IpasOptions opt;
        opt.n_s = n_s;
        opt.max_iterations = 400;
        const Eigen::VectorXd theta = RandomTheta(n_p, 0.0, 10.0, util::MixSeed({5, (std::uint64_t)n_p, (std::uint64_t)rep}));
        const StaticMissionResult r = mission::RunInProcess(pb, opt, theta, util::MixSeed({6, (std::uint64_t)n_p, (std::uint64_t)n_s, (std::uint64_t)rep}));
        ASSERT_TRUE(r.ipas.converged) << "N_P=" << n_p << " N_S=" << n_s << " rep=" << rep;
        const IterationRecord& last = r.ipas.iterations.back();
        EXPECT_LE(last.variance, last.eps1);
        const double eps2_opt = opt.lambda_2 * opt.lambda_2 *
            estimation::PathQuadratic(pb.h, r.true_optimum.path, pb.p_grid, opt.variance);
        const double bound = 3.0 * (std::sqrt(last.eps1) + std::sqrt(eps2_opt));
        ++instances;
        within += (r.final_score.incurred_cost - r.final_score.true_optimal_cost) <= bound;
      }
    }
  }
  // Theorem 1 holds with probability >= 0.9948 per instance.
  EXPECT_GE(within, instances - 1) << within << " of " << instances;
}

TEST(Ipas, RecordsAreConsistentOnTheIllustrativeScenario) {
  // GIVEN the illustrative scenario WHEN IPAS runs THEN its record obeys the algorithm's laws.
  const config::Scenario sc = config::DefaultScenario();
  const StaticProblem pb = config::MakeProblem(sc);
  const Eigen::VectorXd theta = config::TruthTheta(sc);
  const StaticMissionResult r = mission::RunInProcess(pb, sc.ipas, theta, sc.seed);
  ASSERT_TRUE(r.ipas.converged);
  int measured = 0;
  std::set<int> prev_ident;
  const Eigen::VectorXd c_true = pb.FieldOnGrid(theta);
  for (std::size_t i = 0; i < r.ipas.iterations.size(); ++i) {
    const IterationRecord& it = r.ipas.iterations[i];
    measured += static_cast<int>(it.sensors.size());
    EXPECT_EQ(it.total_measurements, measured);
    EXPECT_LE(static_cast<int>(it.sensors.size()), sc.ipas.n_s);
    const std::set<int> ident(it.identified.begin(), it.identified.end());
    EXPECT_TRUE(std::includes(ident.begin(), ident.end(), prev_ident.begin(), prev_ident.end()));
    prev_ident = ident;
    // The incurred cost is never below the true optimum.
    EXPECT_GE(r.scores[i].incurred_cost, r.scores[i].true_optimal_cost - kCostTol);
    EXPECT_NEAR(r.scores[i].incurred_cost, planning::PathCost(c_true, it.path), kCostTol);
    EXPECT_EQ(it.stop, i + 1 == r.ipas.iterations.size());
  }
  EXPECT_EQ(r.ipas.total_measurements, measured);
  // Iteration 1 uses the released code's initial placement: one sensor at the start.
  EXPECT_EQ(r.ipas.iterations[0].sensors, std::vector<int>{pb.start});
}

TEST(Ipas, SameSeedSameRunAndAStarMatchesDijkstra) {
  const config::Scenario sc = config::DefaultScenario();
  const StaticProblem pb = config::MakeProblem(sc);
  const Eigen::VectorXd theta = config::TruthTheta(sc);
  const StaticMissionResult a = mission::RunInProcess(pb, sc.ipas, theta, 3);
  const StaticMissionResult b = mission::RunInProcess(pb, sc.ipas, theta, 3);
  IpasOptions astar = sc.ipas;
  astar.search = planning::GraphSearch::kAStar;
  const StaticMissionResult c = mission::RunInProcess(pb, astar, theta, 3);
  ASSERT_EQ(a.ipas.iterations.size(), b.ipas.iterations.size());
  ASSERT_EQ(a.ipas.iterations.size(), c.ipas.iterations.size());
  for (std::size_t i = 0; i < a.ipas.iterations.size(); ++i) {
    EXPECT_EQ(a.ipas.iterations[i].path, b.ipas.iterations[i].path);
    EXPECT_EQ(a.ipas.iterations[i].variance, b.ipas.iterations[i].variance);
    EXPECT_NEAR(a.ipas.iterations[i].estimated_cost, c.ipas.iterations[i].estimated_cost, kCostTol);
  }
}

TEST(Ipas, OptionsChangeTheRunAsDocumented) {
  const config::Scenario sc = config::DefaultScenario();
  const StaticProblem pb = config::MakeProblem(sc);
  const Eigen::VectorXd theta = config::TruthTheta(sc);
  for (auto update : {estimation::UpdateForm::kInformation, estimation::UpdateForm::kTMatrix}) {
    for (auto var : {estimation::VarianceMode::kPaper, estimation::VarianceMode::kExact}) {
      for (auto replan : {ReplanRule::kEvery, ReplanRule::kEps2}) {
        for (auto init : {InitialPlacement::kStart, InitialPlacement::kSpread, InitialPlacement::kRandom}) {
          IpasOptions o = sc.ipas;
          o.update = update;
          o.variance = var;
          o.replan = replan;
          o.initial = init;
          o.placement_seed = 77;
          o.max_iterations = 200;
          const StaticMissionResult r = mission::RunInProcess(pb, o, theta, sc.seed);
          ASSERT_TRUE(r.ipas.failure.empty());
          EXPECT_TRUE(r.ipas.converged);
          const auto& first = r.ipas.iterations.front();
          if (init == InitialPlacement::kSpread) {
            EXPECT_EQ(first.sensors.size(), std::size_t(sc.ipas.n_s));
          }
          if (init == InitialPlacement::kRandom) {
            std::set<int> uniq(first.sensors.begin(), first.sensors.end());
            EXPECT_EQ(uniq.size(), first.sensors.size());
          }
        }
      }
    }
  }
}

TEST(Ipas, InformationCriterionStopsWhenPathInformationReachesItsThreshold) {
  const config::Scenario sc = config::DefaultScenario();
  const StaticProblem pb = config::MakeProblem(sc);
  IpasOptions o = sc.ipas;
  o.stop = StopCriterion::kInformation;
  o.gamma = 0.2;
  const StaticMissionResult r = mission::RunInProcess(pb, o, config::TruthTheta(sc), sc.seed);
  ASSERT_TRUE(r.ipas.converged);
  for (const auto& it : r.ipas.iterations) {
    EXPECT_EQ(it.stop, it.information >= it.eps_info);
    EXPECT_GT(it.eps_info, 0.0);
  }
}

}  // namespace
}  // namespace ipas
