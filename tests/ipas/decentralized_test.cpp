// IPAST with decentralized estimation (Sec. 7.5): the in-process engine's network step, against
// independent computations (a centralized full-row run, a stand-alone local filter, the chi-square
// distribution).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "mission/inproc_engine.h"
#include "config/scenario.h"
#include "estimation/consistency.h"
#include "ipas/ipast.h"
#include "ipast_fixture.h"
#include "util/rng.h"

namespace ipas {
namespace {

using estimation::EstimationMode;
using estimation::GraphKind;

constexpr double kEstimateTol = 1e-6;

using Fixture = test_support::IpastFixture;

IpastOptions WithMode(IpastOptions o, EstimationMode mode, GraphKind graph, int rounds = 5,
                      double radius = 1.0) {
  o.network.mode = mode;
  o.network.graph = graph;
  o.network.rounds = rounds;
  o.network.radius = radius;
  return o;
}

// The actor's estimate after every tick.
struct Trace {
  std::vector<Eigen::VectorXd> theta;
  std::vector<Eigen::MatrixXd> p;
  IpastObserver Observer() {
    return [this](const IpastTickView& v) {
      theta.push_back(v.actor->filter().theta());
      p.push_back(v.actor->filter().covariance());
    };
  }
};

// A small time-varying instance (N_G = 36, N_P = 9, N_S = 3, t_f = 4 s) whose prior is the
// truth's distribution, Theta_0 ~ N(0, lambda_0 I), as NEES consistency requires.
const char* kSmall =
    "kind: ipast\nname: small\ngrid: {n_r: 6}\nfield: {n_p: 9, offset: 10.0}\n"
    "sensors: {n_s: 3, noise_std: 0.1, initial: spread}\nestimation: {lambda_0: 4.0}\n"
    "dynamics: {alpha: 0.001, q: 0.05}\n"
    "time: {t_final: 4.0, dt_kf: 0.05, dt_m: 0.1, dt_c: 0.2, dt_p: 0.5, dt_r: 0.5, dt_s: 0.25}\n"
    "ipast: {lambda_1: 25.0, planner: nowait}\n";

TEST(DecentralizedIpast, CentralizedMeanNeesLiesInTheChiSquareBandOverOneHundredRuns) {
  // GIVEN 100 seeded runs of the small instance, each with its own truth Theta_0 ~ N(0, lambda_0 I)
  Fixture f(config::ParseScenario(kSmall));
  const int n_p = f.problem->basis.size(), runs = 100, at_tick = 30;
  const estimation::ChiSquareBand band = estimation::MeanNeesBand(n_p, runs);
  struct ModeCase {
    EstimationMode mode;
    double sum = 0.0;
  };
  std::vector<ModeCase> modes = {{EstimationMode::kCentralized}, {EstimationMode::kIcf},
                                 {EstimationMode::kKcf}, {EstimationMode::kLocal}};
  for (int run = 0; run < runs; ++run) {
    util::Rng rng(util::MixSeed({0xC0515, static_cast<std::uint64_t>(run)}));
    IpastSetup setup = f.setup;
    setup.seed = 1000 + run;
    setup.theta0.resize(n_p);
    for (int n = 0; n < n_p; ++n) setup.theta0[n] = std::sqrt(f.sc.ipast.lambda_0) * rng.Normal();
    for (ModeCase& m : modes) {
      // WHEN each mode runs the mission (ring of 4 nodes, L = 5 for the network modes)
      const IpastMissionResult r =
          mission::RunInProcess(setup, WithMode(f.sc.ipast, m.mode, GraphKind::kRing));
      ASSERT_GT(static_cast<int>(r.estimation.size()), at_tick) << "run " << run;
      m.sum += r.estimation[at_tick].nees;
    }
  }
  // THEN the centralized filter's mean NEES at a fixed tick lies in the 95% band of
  // chi2(100 n_p) / 100; the other modes' are reported (docs/RESULTS.md).
  std::printf("mean NEES at tick %d over %d runs, n_p = %d, 95%% band [%.4f, %.4f]\n", at_tick,
              runs, n_p, band.lo, band.hi);
  for (const ModeCase& m : modes)
    std::printf("  %-12s %.4f\n", estimation::ModeName(m.mode), m.sum / runs);
  const double centralized = modes[0].sum / runs;
  EXPECT_GE(centralized, band.lo);
  EXPECT_LE(centralized, band.hi);
}

TEST(DecentralizedIpast, IcfWithManyRoundsOnACompleteGraphIsTheCentralizedFullRowFilter) {
  // GIVEN the illustrative mission, centralized with the full-row update, and ICF with L = 20 on
  // the complete graph of the two sensors and the actor
  Fixture f = Fixture::File("ipast_illustrative.yaml");
  IpastOptions full = f.sc.ipast;
  full.update = estimation::KalmanUpdate::kFullRow;
  Trace central, icf;
  // WHEN both run
  const IpastMissionResult rc = mission::RunInProcess(f.setup, full, nullptr, central.Observer());
  const IpastMissionResult ri = mission::RunInProcess(
      f.setup, WithMode(f.sc.ipast, EstimationMode::kIcf, GraphKind::kComplete, 20), nullptr,
      icf.Observer());
  // THEN the actor's ICF estimate and covariance equal the centralized ones at every tick
  ASSERT_EQ(central.theta.size(), icf.theta.size());
  double max_theta = 0.0, max_p = 0.0;
  for (std::size_t k = 0; k < central.theta.size(); ++k) {
    max_theta = std::max(max_theta, (central.theta[k] - icf.theta[k]).cwiseAbs().maxCoeff());
    max_p = std::max(max_p, (central.p[k] - icf.p[k]).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(max_theta, kEstimateTol);
  EXPECT_LT(max_p, kEstimateTol);
  std::printf("ICF L = 20, complete graph vs centralized full-row over %zu ticks: max |dtheta| "
              "%.2e, max |dP| %.2e\n", central.theta.size(), max_theta, max_p);
  // ... and so the mission makes the same decisions.
  ASSERT_EQ(rc.plans.size(), ri.plans.size());
  for (std::size_t i = 0; i < rc.plans.size(); ++i)
    EXPECT_EQ(rc.plans[i].vertices, ri.plans[i].vertices) << "plan " << i + 1;
  EXPECT_EQ(rc.outcome, ri.outcome);
  // Every node publishes once per round of every tick: 3 nodes x 20 rounds x ticks.
  const long ticks = static_cast<long>(ri.estimation.size());
  for (long m : ri.node_messages) EXPECT_EQ(m, 20 * ticks);
  EXPECT_EQ(ri.node_bytes[0],
            20 * ticks * static_cast<long>(estimation::IcfMessageBytes(f.problem->basis.size())));
}

TEST(DecentralizedIpast, ASensorWithoutLinksDegradesToItsLocalFilterAndTheMissionEnds) {
  // GIVEN a disk graph whose radius (0.01) is below the grid spacing (2 / 19): an agent has a
  // link only while it shares a vertex with another (sensor 0 starts at the actor's start)
  Fixture f = Fixture::File("ipast_illustrative.yaml");
  const IpastOptions o = WithMode(f.sc.ipast, EstimationMode::kIcf, GraphKind::kDisk, 5, 0.01);
  // Independent local filters fed with each sensor's own measurements.
  std::vector<estimation::LocalNode> reference;
  for (int i = 0; i < o.n_s; ++i)
    reference.emplace_back(i, estimation::LinearModel::FromDynamics(f.setup.dynamics), o.lambda_0);
  std::vector<bool> linked_yet(o.n_s, false);
  int isolated_ticks = 0, measured = 0;
  double max_err = 0.0;
  // WHEN the mission runs
  const IpastMissionResult r = mission::RunInProcess(
      f.setup, o, nullptr, [&](const IpastTickView& v) {
        ASSERT_NE(v.topology, nullptr);
        for (int i = 0; i < o.n_s; ++i) {
          reference[i].Predict();
          reference[i].Update((*v.measurements)[i]);
          linked_yet[i] = linked_yet[i] || v.topology->graph.Degree(i) != 0;
          if (linked_yet[i]) continue;
          ++isolated_ticks;
          measured += (*v.measurements)[i].h.rows() > 0;
          const estimation::NetworkNode& node = *(*v.sensor_filters)[i];
          max_err = std::max(max_err, (node.mean() - reference[i].mean()).cwiseAbs().maxCoeff());
          max_err = std::max(
              max_err, (node.covariance() - reference[i].covariance()).cwiseAbs().maxCoeff());
        }
      });
  // THEN while a sensor has had no link its filter is its local filter, however many rounds
  // run, and it sends nothing ...
  EXPECT_GT(isolated_ticks, 100);
  EXPECT_GT(measured, 10);
  EXPECT_LT(max_err, 1e-9);
  for (int i = 0; i < o.n_s; ++i) {
    if (!linked_yet[i]) {
      EXPECT_EQ(r.node_messages[i], 0) << "sensor " << i;
    }
  }
  // ... and the mission still ends inside its window with a stated outcome.
  EXPECT_TRUE(r.outcome == "arrived" || r.outcome == "not_converged" || r.outcome == "plan_fail")
      << r.outcome;
  EXPECT_LE(r.final_tick, ToTicks(o).final_tick);
  EXPECT_FALSE(r.plans.empty());
  std::printf("radius 0.01: outcome %s at tick %d; %d sensor-ticks before a first link\n",
              r.outcome.c_str(), r.final_tick, isolated_ticks);
}

TEST(DecentralizedIpast, LinksThatDropAndReturnStillLetTheMissionArrive) {
  // GIVEN a disk radius (2.0 in the workspace [-1, 1]^2) at which a sensor is out of everyone's
  // range at some ticks
  Fixture f = Fixture::File("ipast_illustrative.yaml");
  const IpastOptions o = WithMode(f.sc.ipast, EstimationMode::kIcf, GraphKind::kDisk, 5, 2.0);
  int isolated_sensor_ticks = 0;
  const IpastMissionResult r = mission::RunInProcess(f.setup, o, nullptr, [&](const IpastTickView& v) {
    for (int i = 0; i < o.n_s; ++i) isolated_sensor_ticks += v.topology->graph.Degree(i) == 0;
  });
  // THEN links did drop, and the mission arrived anyway.
  EXPECT_GT(isolated_sensor_ticks, 0);
  EXPECT_EQ(r.outcome, "arrived");
}

TEST(DecentralizedIpast, KcfStaysBoundedOnTheLongHorizonScenario) {
  // GIVEN the long-horizon scenario (N_P = 100, N_S = 10, Q^c = I, dt_r = 10 s), cut to 14 s so
  // that one full reconfiguration cycle runs (281 ticks; the full 100 s costs ~40 s of 100 x 100
  // algebra on 11 nodes)
  Fixture f = Fixture::File("ipast_long_ns10.yaml");
  IpastOptions o = f.sc.ipast;
  o.t_final = 14.0;
  const estimation::LinearModel model = estimation::LinearModel::FromDynamics(f.setup.dynamics);
  const int n_p = f.problem->basis.size();
  // The uninformed actor, for scale: estimate 0 (A 0 = 0), P_k = A P_{k-1} A^T + Q.
  Eigen::MatrixXd p_open = o.lambda_0 * Eigen::MatrixXd::Identity(n_p, n_p);
  std::vector<double> tr_kcf, tr_open, sq_open;
  // WHEN the actor plans on its KCF node (ring of 11 nodes)
  const IpastMissionResult kcf = mission::RunInProcess(
      f.setup, WithMode(o, EstimationMode::kKcf, GraphKind::kRing), nullptr,
      [&](const IpastTickView& v) {
        p_open = model.a * p_open * model.a.transpose() + model.q;
        tr_kcf.push_back(v.actor->filter().covariance().trace());
        tr_open.push_back(p_open.trace());
        sq_open.push_back(v.truth->squaredNorm() / n_p);
      });
  // THEN the actor's covariance never exceeds the uninformed one (KCF only adds information),
  // its error stays finite, of the size its covariance claims (mean NEES < 2 n_p), and below
  // the uninformed error
  const std::size_t n = kcf.estimation.size(), half = n / 2;
  ASSERT_EQ(n, 281u);
  double sq_kcf = 0.0, sq_unf = 0.0, nees = 0.0, max_rmse = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    ASSERT_TRUE(std::isfinite(kcf.estimation[k].rmse)) << k;
    EXPECT_LE(tr_kcf[k], tr_open[k] * (1.0 + 1e-12)) << k;
    max_rmse = std::max(max_rmse, kcf.estimation[k].rmse);
    if (k < half) continue;
    sq_kcf += kcf.estimation[k].rmse * kcf.estimation[k].rmse;
    sq_unf += sq_open[k];
    nees += kcf.estimation[k].nees;
  }
  // (Ten point sensors for 100 parameters under Q^c = I: the gain over the uninformed actor is
  // small here, ~1%, but it must be a gain.)
  EXPECT_LT(sq_kcf, sq_unf);
  EXPECT_LT(nees / (n - half), 2.0 * n_p);
  EXPECT_LT(tr_kcf.back(), tr_open.back());
  std::printf("KCF long horizon (%zu ticks): max RMSE %.3f; 2nd half mean sq RMSE KCF %.3f, "
              "uninformed %.3f; mean NEES %.1f (n_p %d); trace P %.1f vs %.1f\n",
              n, max_rmse, sq_kcf / (n - half), sq_unf / (n - half), nees / (n - half), n_p,
              tr_kcf.back(), tr_open.back());
}

TEST(DecentralizedIpast, TheSameSeedGivesIdenticalRecordsInEveryMode) {
  Fixture f = Fixture::File("ipast_illustrative.yaml");
  for (EstimationMode mode : {EstimationMode::kCentralized, EstimationMode::kIcf,
                              EstimationMode::kKcf, EstimationMode::kLocal}) {
    const IpastOptions o = WithMode(f.sc.ipast, mode, GraphKind::kDisk, 3, 1.0);
    const IpastMissionResult a = mission::RunInProcess(f.setup, o);
    const IpastMissionResult b = mission::RunInProcess(f.setup, o);
    const char* name = estimation::ModeName(mode);
    ASSERT_EQ(a.estimation.size(), b.estimation.size()) << name;
    for (std::size_t k = 0; k < a.estimation.size(); ++k) {
      // Bit for bit: == on doubles, not a tolerance.
      EXPECT_EQ(a.estimation[k].rmse, b.estimation[k].rmse) << name << " tick " << k;
      EXPECT_EQ(a.estimation[k].nees, b.estimation[k].nees) << name << " tick " << k;
      EXPECT_EQ(a.estimation[k].messages, b.estimation[k].messages) << name;
      EXPECT_EQ(a.timeline[k].var_current, b.timeline[k].var_current) << name;
    }
    ASSERT_EQ(a.plans.size(), b.plans.size()) << name;
    for (std::size_t i = 0; i < a.plans.size(); ++i) {
      EXPECT_EQ(a.plans[i].vertices, b.plans[i].vertices) << name;
      EXPECT_EQ(a.plans[i].variance, b.plans[i].variance) << name;
      EXPECT_EQ(a.plans[i].theta_hat, b.plans[i].theta_hat) << name;
    }
    EXPECT_EQ(a.incurred_cost, b.incurred_cost) << name;
    EXPECT_EQ(a.node_bytes, b.node_bytes) << name;
  }
}

TEST(DecentralizedIpast, CentralizedModeIsUntouchedByTheNetworkKeys) {
  // GIVEN centralized mode with non-default network keys: they must not matter.
  Fixture f = Fixture::File("ipast_illustrative.yaml");
  const IpastMissionResult a = mission::RunInProcess(f.setup, f.sc.ipast);
  const IpastMissionResult b = mission::RunInProcess(
      f.setup, WithMode(f.sc.ipast, EstimationMode::kCentralized, GraphKind::kDisk, 17, 0.01));
  ASSERT_EQ(a.plans.size(), b.plans.size());
  for (std::size_t i = 0; i < a.plans.size(); ++i) EXPECT_EQ(a.plans[i].theta_hat, b.plans[i].theta_hat);
  EXPECT_EQ(a.incurred_cost, b.incurred_cost);
  for (long m : b.node_messages) EXPECT_EQ(m, 0);
}

}  // namespace
}  // namespace ipas
