#include "mission/inproc_engine.h"
#include "ipas/ipast.h"

#include <gtest/gtest.h>

#include <cmath>

#include "config/scenario.h"

namespace ipas {
namespace {

constexpr double kCostTol = 1e-9;

struct Fixture {
  config::Scenario sc;
  std::unique_ptr<StaticProblem> problem;
  IpastSetup setup;

  explicit Fixture(const std::string& file) {
    sc = config::LoadScenario(std::string(IPAS_SOURCE_DIR) + "/configs/" + file);
    problem = std::make_unique<StaticProblem>(config::MakeProblem(sc));
    setup.problem = problem.get();
    const int np = problem->basis.size();
    setup.dynamics = field::Discretise(field::DiffusionMatrix(problem->basis, problem->grid, sc.dynamics),
                                       sc.dynamics.q * Eigen::MatrixXd::Identity(np, np), sc.ipast.dt_kf);
    setup.theta0 = config::TruthTheta(sc);
    setup.seed = sc.seed;
  }
};

TEST(Ipast, IllustrativeTimelineFollowsAppendixCTickByTick) {
  // GIVEN Sec. 6.4.1's phases (dt_c = 0.2, dt_p = 1, dt_r = 2, dt_m = 0.1, dt_kf = 0.05)
  Fixture f("ipast_illustrative.yaml");
  const IpastOptions& o = f.sc.ipast;
  const IpastMissionResult r = mission::RunInProcess(f.setup, o);
  ASSERT_EQ(r.outcome, "arrived");
  ASSERT_GE(r.plans.size(), 2u);
  // THEN planning starts at t = 0.2, the first plan is in at 1.2, reconfiguration is done at
  // 3.2, and every later cycle takes dt_r + dt_c + dt_p = 3.2 s = 64 ticks.
  EXPECT_EQ(r.plans[0].start_tick, 4);
  EXPECT_EQ(r.plans[0].ready_tick, 24);
  EXPECT_EQ(r.reconfigs[0].tick, 24);
  EXPECT_EQ(r.reconfigs[0].done_tick, 64);
  const int c = 4, p = 20, rr = 40;
  for (std::size_t k = 0; k < r.plans.size(); ++k) {
    const int ready = c + p + static_cast<int>(k) * (rr + c + p);
    EXPECT_EQ(r.plans[k].ready_tick, ready) << "plan " << k + 1;
    EXPECT_EQ(r.plans[k].start_tick, ready - p);
    EXPECT_EQ(r.plans[k].accepted, k + 1 == r.plans.size());
    EXPECT_EQ(r.plans[k].variance <= r.plans[k].eps1, r.plans[k].accepted);
    if (k + 1 < r.plans.size()) {
      EXPECT_EQ(r.reconfigs[k].tick, ready);
      EXPECT_EQ(r.reconfigs[k].done_tick, ready + rr);
    }
    // Appendix C's counter: 1 for the first plan, then one more per completed reconfiguration
    // plus the start-up increment at the first plan (lines 18-20).
    EXPECT_EQ(r.plans[k].l, k == 0 ? 1 : static_cast<int>(k) + 2);
  }
  EXPECT_EQ(r.reconfigs.size(), r.plans.size() - 1);
  // Execution: one grid edge per dt_s = 5 ticks from the accepted plan's start.
  const PlanRecord& fin = r.plans.back();
  EXPECT_EQ(r.arrival_tick, fin.ready_tick + 5 * (static_cast<int>(fin.vertices.size()) - 1));
  EXPECT_EQ(fin.vertices.front(), f.problem->start);
  EXPECT_EQ(fin.vertices.back(), f.problem->goal);
  // Measurements: every sensor every 2 ticks, except while reconfiguring [tick, done_tick)
  int expected = 0;
  // (Line 31 runs after line 26 has set t_rd, so the reconfiguration tick itself has none.)
  for (int k = 0; k <= r.final_tick; k += 2) {
    bool reconfiguring = false;
    for (const ReconfigRecord& rc : r.reconfigs) reconfiguring |= k >= rc.tick && k < rc.done_tick;
    if (!reconfiguring) expected += o.n_s;
  }
  EXPECT_EQ(r.measurements_applied, expected);
  EXPECT_EQ(r.dropped_reports, 0);
}

TEST(Ipast, PropositionTwoTermsAddUpOverEachCycle) {
  // The three (5.22) terms of plan l telescope to Var[J_l | P(t_pd)] - Var[J_l | P(t_rc)]; the
  // watched-path timeline gives both ends independently.
  Fixture f("ipast_illustrative.yaml");
  const IpastMissionResult first = mission::RunInProcess(f.setup, f.sc.ipast);
  ASSERT_GE(first.plans.size(), 3u);
  const PlanRecord& pl = first.plans[2];
  const IpastMissionResult r = mission::RunInProcess(f.setup, f.sc.ipast, &pl.vertices);
  const PlanRecord& p = r.plans[2];
  ASSERT_TRUE(p.has_prop2);
  const int t_rc = r.reconfigs[1].tick;
  // timeline[k] holds the state at the end of tick k; "entering tick k" is timeline[k - 1].
  const double var_pd = r.timeline[p.ready_tick - 1].var_watch;
  const double var_rc = r.timeline[t_rc - 1].var_watch;
  EXPECT_NEAR(p.prop2_reconfig + p.prop2_collect + p.prop2_plan, var_pd - var_rc,
              1e-9 * std::max(1.0, std::abs(var_rc)));
  EXPECT_NEAR(p.variance, var_pd, 1e-9 * std::max(1.0, var_pd));
  // (The signs depend on P against P_inf: an unmeasured basis starts at lambda_0 = 1000, far
  // above P_inf, so even without measurements its variance decays toward P_inf.)
}

TEST(Ipast, IllustrativeEndsConfidentAndNearTheTrueOptimum) {
  Fixture f("ipast_illustrative.yaml");
  const IpastMissionResult r = mission::RunInProcess(f.setup, f.sc.ipast);
  ASSERT_EQ(r.outcome, "arrived");
  const PlanRecord& fin = r.plans.back();
  EXPECT_LE(fin.variance, fin.eps1);
  // Corollary 1's analogue: the incurred cost is within 3 sqrt(eps1) of the true optimum
  // from the accepted plan's start time.
  EXPECT_LE(r.incurred_cost - r.plan_true_optimum.back(), 3.0 * std::sqrt(fin.eps1));
  EXPECT_GE(r.incurred_cost, r.plan_true_optimum.back() - kCostTol);
}

TEST(Ipast, RefereeScoresWithTheRealisedTruth) {
  Fixture f("ipast_illustrative.yaml");
  const IpastOptions& o = f.sc.ipast;
  const IpastMissionResult r = mission::RunInProcess(f.setup, o);
  // Independent replay of the truth: the same field node and seed.
  FieldNode truth(*f.problem, f.setup.dynamics, f.setup.theta0, f.setup.seed);
  truth.AdvanceTo(ToTicks(o).final_tick);
  for (std::size_t i = 0; i < r.plans.size(); ++i) {
    const PlanRecord& p = r.plans[i];
    double j = 0.0;
    for (std::size_t l = 1; l < p.vertices.size(); ++l) {
      const Eigen::VectorXd& th = truth.history()[p.ready_tick + 5 * l];
      j += f.problem->offset + f.problem->h.row(p.vertices[l]).dot(th);
    }
    EXPECT_NEAR(r.plan_true_cost[i], j, 1e-9 * j);
    EXPECT_GE(r.plan_true_cost[i], r.plan_true_optimum[i] - kCostTol);
  }
  EXPECT_LE(r.true_optimal_wait_from_0, r.true_optimal_nowait_from_0 + kCostTol);
}

TEST(Ipast, ReportsPlanFailWhenTheWindowIsTooShort) {
  Fixture f("ipast_illustrative.yaml");
  IpastOptions o = f.sc.ipast;
  o.t_final = 5.0;  // 38 edges at 0.25 s need 9.5 s; the first plan starts at t_pd = 1.2
  const IpastMissionResult r = mission::RunInProcess(f.setup, o);
  EXPECT_EQ(r.outcome, "plan_fail");
  ASSERT_EQ(r.plans.size(), 1u);
  EXPECT_EQ(r.plans[0].status, planning::PlannerStatus::kNoPathInWindow);
  EXPECT_EQ(r.arrival_tick, -1);
  // Just long enough: 1.2 + 38 * 0.25 = 10.7 s admits exactly the no-wait corner-to-corner path.
  o.t_final = 10.7;
  const IpastMissionResult ok = mission::RunInProcess(f.setup, o);
  ASSERT_FALSE(ok.plans.empty());
  EXPECT_EQ(ok.plans[0].status, planning::PlannerStatus::kExactSolution);
  EXPECT_EQ(ok.plans[0].vertices.size(), 39u);
}

TEST(Ipast, SameSeedSameMissionDifferentSeedDifferentMission) {
  Fixture f("ipast_illustrative.yaml");
  const IpastMissionResult a = mission::RunInProcess(f.setup, f.sc.ipast);
  const IpastMissionResult b = mission::RunInProcess(f.setup, f.sc.ipast);
  ASSERT_EQ(a.plans.size(), b.plans.size());
  for (std::size_t i = 0; i < a.plans.size(); ++i) {
    EXPECT_EQ(a.plans[i].vertices, b.plans[i].vertices);
    EXPECT_EQ(a.plans[i].variance, b.plans[i].variance);
  }
  f.setup.seed = 2;
  const IpastMissionResult c = mission::RunInProcess(f.setup, f.sc.ipast);
  // P does not depend on the measured values, the estimate does.
  EXPECT_NE(a.plans[0].estimated_cost, c.plans[0].estimated_cost);
}

TEST(Ipast, MalformedReportsAreDroppedAndCounted) {
  Fixture f("ipast_illustrative.yaml");
  const IpastOptions& o = f.sc.ipast;
  ActorNode clean(*f.problem, f.setup.dynamics, o, {0, 210}, {0, 4});
  ActorNode noisy(*f.problem, f.setup.dynamics, o, {0, 210}, {0, 4});
  auto good = [](int id, int v, double z) {
    SensorReport r;
    r.sensor_id = id;
    r.vertex = v;
    r.tick = 0;
    r.has_measurement = true;
    r.state = SensorState::kMeasuring;
    r.z = z;
    return r;
  };
  const std::vector<SensorReport> reports = {good(0, 0, 5.0), good(1, 210, 7.0)};
  std::vector<SensorReport> bad = reports;
  bad.push_back(good(7, 0, 1.0));                        // unknown sensor id
  bad.push_back(good(0, 0, std::nan("")));               // NaN
  SensorReport stale = good(1, 210, 3.0);
  stale.tick = -3;                                       // stale tick
  bad.push_back(stale);
  bad.push_back(good(1, 399, 2.0));                      // not where the sensor was sent
  bad.push_back(good(1, 100000, 2.0));                   // off the grid
  clean.Tick(0, reports);
  noisy.Tick(0, bad);
  EXPECT_EQ(noisy.dropped_reports(), 5);
  EXPECT_EQ(noisy.measurements_applied(), 2);
  EXPECT_TRUE(noisy.filter().theta().isApprox(clean.filter().theta()));
  EXPECT_TRUE(noisy.filter().covariance().isApprox(clean.filter().covariance()));
}

}  // namespace
}  // namespace ipas

namespace ipas {
namespace {

TEST(Ipast, DoorsScenarioWaitingIpastIsAtMostNoWaitIpast) {
  Fixture wait("ipast_doors.yaml"), nowait("ipast_doors_nowait.yaml");
  const IpastMissionResult w = mission::RunInProcess(wait.setup, wait.sc.ipast);
  const IpastMissionResult n = mission::RunInProcess(nowait.setup, nowait.sc.ipast);
  ASSERT_EQ(w.outcome, "arrived");
  ASSERT_EQ(n.outcome, "arrived");
  EXPECT_LE(w.incurred_cost, n.incurred_cost);
  EXPECT_GT(w.plans.back().waits, 0);  // the accepted waiting plan does wait
  EXPECT_LE(w.true_optimal_wait_from_0, w.true_optimal_nowait_from_0);
}

}  // namespace
}  // namespace ipas
