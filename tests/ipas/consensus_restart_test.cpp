// Sensors killed and restarted in the network modes (icf | kcf): the restarted node takes its
// filter's prior from its neighbours' estimates of the end of the last step (state transfer).
// The combination against closed forms, and whole in-process missions against an independent
// combination of the sources' estimates, the topology's neighbours and the clean mission.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <vector>

#include <Eigen/Dense>

#include "estimation/network.h"
#include "ipas/ipast.h"
#include "ipast_fixture.h"
#include "mission/consensus_step.h"
#include "mission/inproc_engine.h"
#include "mission/memory_ports.h"
#include "mission/sensor_checkpoint.h"
#include "config/scenario.h"

namespace ipas {
namespace {

using estimation::EstimationMode;
using estimation::NodeEstimate;

constexpr double kCombineTol = 1e-12;
constexpr double kPriorTol = 1e-9;
// The killed mission's mean RMSE of the actor's estimate over the mission may exceed the clean
// one's by at most this factor: state transfer is not exact, but it must not throw the network
// off (measured: docs/ALGORITHMS.md, Restarts by state transfer).
constexpr double kRmseFactor = 1.25;
constexpr double kRadius = 0.3;  // the disk graph's, workspace units

using Fixture = test_support::IpastFixture;

NodeEstimate Estimate(int from, Eigen::VectorXd mean, Eigen::MatrixXd cov) {
  return {from, std::move(mean), std::move(cov)};
}

TEST(StateTransferPrior, IcfAveragesTheInformationPairsAndKcfTheEstimatesAndCovariances) {
  Eigen::Matrix2d p1, p2;
  p1 << 2.0, 0.5, 0.5, 1.0;
  p2 << 1.0, -0.2, -0.2, 3.0;
  const Eigen::Vector2d x1(1.0, -2.0), x2(0.5, 4.0);
  // Given out of order: combined in ascending sender.
  const std::vector<NodeEstimate> in = {Estimate(7, x2, p2), Estimate(3, x1, p1)};
  const Eigen::Matrix2d j = 0.5 * (p1.inverse() + p2.inverse());
  const Eigen::Vector2d x = j.inverse() * (0.5 * (p1.inverse() * x1 + p2.inverse() * x2));
  const NodeEstimate icf = estimation::NetworkNode::Combine(EstimationMode::kIcf, in);
  EXPECT_LT((icf.mean - x).cwiseAbs().maxCoeff(), kCombineTol);
  EXPECT_LT((icf.covariance - j.inverse()).cwiseAbs().maxCoeff(), kCombineTol);
  EXPECT_EQ(icf.covariance(0, 1), icf.covariance(1, 0));
  const NodeEstimate kcf = estimation::NetworkNode::Combine(EstimationMode::kKcf, in);
  EXPECT_LT((kcf.mean - 0.5 * (x1 + x2)).cwiseAbs().maxCoeff(), kCombineTol);
  EXPECT_LT((kcf.covariance - 0.5 * (p1 + p2)).cwiseAbs().maxCoeff(), kCombineTol);
  // One source: its estimate.
  const NodeEstimate one = estimation::NetworkNode::Combine(EstimationMode::kIcf, {in[1]});
  EXPECT_LT((one.mean - x1).cwiseAbs().maxCoeff(), kCombineTol);
  EXPECT_THROW(estimation::NetworkNode::Combine(EstimationMode::kKcf, {}), std::invalid_argument);
  EXPECT_THROW(estimation::NetworkNode::Combine(EstimationMode::kIcf, {in[0], in[0]}),
               std::invalid_argument);
  EXPECT_THROW(estimation::NetworkNode::Combine(EstimationMode::kLocal, in), std::invalid_argument);
}

// Two nodes over memory queues: a request for a step not finished yet is held, answered once
// the step is, from the copy saved then; a repeat after the node went on is dropped; a reply is
// never taken for a round message.
TEST(StateTransferStep, ARequestIsAnsweredFromTheCopyOfTheStepItAsksFor) {
  const Fixture f = Fixture::File("ipast_illustrative.yaml");
  IpastOptions o = f.sc.ipast;
  o.network.mode = EstimationMode::kKcf;
  const estimation::LinearModel model = estimation::LinearModel::FromDynamics(f.setup.dynamics);
  estimation::NetworkNode a(0, o.network, model, o.lambda_0), b(1, o.network, model, o.lambda_0);
  std::vector<mission::memory::Queue<mission::ConsensusEnvelope>> inbox(2);
  mission::memory::Consensus pa(&inbox, 0), pb(&inbox, 1);
  mission::ConsensusStep sa(0), sb(1);
  estimation::NetworkOptions two = o.network;
  two.graph = estimation::GraphKind::kComplete;
  const estimation::NetworkTopology topo =
      estimation::BuildTopology(two, {Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0)});
  // Node 1 asks for the end of step 0 before node 0 has run it: held.
  estimation::NetworkNode rejoining(1, o.network, model, o.lambda_0);
  mission::ConsensusStep sr(1);
  sr.BeginTransfer(&rejoining, 0, {0});
  mission::memory::Consensus pr(&inbox, 1);
  EXPECT_FALSE(sr.AdvanceTransfer(pr));
  sa.Serve(pa);
  EXPECT_TRUE(inbox[1].Take() == std::nullopt);
  // Step 0 of nodes 0 and 1 (node 0 first finds the request, then b's round message).
  a.Predict();
  b.Predict();
  sa.Begin(&a, {}, topo);
  sb.Begin(&b, {}, topo);
  EXPECT_FALSE(sa.Advance(pa));
  // b's inbox holds a's round message; the reply comes only after a's step.
  EXPECT_TRUE(sb.Advance(pb));
  EXPECT_TRUE(sa.Advance(pa));
  ASSERT_TRUE(sa.saved().has_value());
  EXPECT_EQ(sa.saved_steps(), 1);
  ASSERT_TRUE(sr.AdvanceTransfer(pr));
  EXPECT_EQ(rejoining.steps(), 1);
  EXPECT_EQ(rejoining.mean(), a.mean());
  EXPECT_EQ(rejoining.covariance(), a.covariance());
  // Between steps a repeat of the request is answered from the copy of step 0's end; node 1
  // takes that reply in the middle of its next step: not a round message, dropped, and the step
  // goes on.
  const mission::ConsensusEnvelope repeat{1, 0, 0, 0, std::nullopt,
                                          mission::ConsensusKind::kStateRequest, std::nullopt};
  pr.Send(0, repeat);
  sa.Serve(pa);
  a.Predict();
  b.Predict();
  sa.Begin(&a, {}, topo);
  sb.Begin(&b, {}, topo);
  EXPECT_FALSE(sb.Advance(pb));
  EXPECT_EQ(sb.dropped(), 1);
  EXPECT_TRUE(sa.Advance(pa));
  EXPECT_TRUE(sb.Advance(pb));
  EXPECT_EQ(b.steps(), 2);
  // Once node 0 has finished step 1, a request for step 0's end is a stale repeat: dropped.
  EXPECT_EQ(sa.saved_steps(), 2);
  const long dropped = sa.dropped();
  pr.Send(0, repeat);
  sa.Serve(pa);
  EXPECT_EQ(sa.dropped(), dropped + 1);
  EXPECT_TRUE(inbox[1].Take() == std::nullopt);
}

TEST(StateTransferCheckpoint, TheNetworkStateRoundTripsThroughJson) {
  mission::SensorCheckpoint c;
  c.sensor_id = 1;
  c.tick = 7;
  c.networked = true;
  c.view = {3, 17, 40};
  c.transfer_from = {0, 2};
  c.messages_sent = 35;
  c.bytes_sent = 4200;
  const mission::SensorCheckpoint back =
      mission::SensorCheckpointFromJson(nlohmann::json::parse(mission::ToJson(c).dump()), 1, 10);
  EXPECT_TRUE(back.networked);
  EXPECT_EQ(back.view, c.view);
  EXPECT_EQ(back.transfer_from, c.transfer_from);
  EXPECT_EQ(back.messages_sent, 35);
  EXPECT_EQ(back.bytes_sent, 4200);
  mission::SensorCheckpoint central;
  EXPECT_FALSE(mission::ToJson(central).contains("network"));
}

// What every tick's observer sees: every node's estimate at the end of the tick's step, the
// step's topology, and the priors restarted sensors took.
struct Watch {
  std::map<int, std::vector<NodeEstimate>> nodes;  // by tick, node id order
  std::map<int, estimation::NetworkTopology> topology;
  std::vector<std::pair<int, std::pair<int, NodeEstimate>>> priors;  // (tick, (sensor, prior))
  IpastObserver Observer() {
    return [this](const IpastTickView& v) {
      std::vector<NodeEstimate>& at = nodes[v.tick];
      for (const estimation::NetworkNode* s : *v.sensor_filters)
        at.push_back({s->id(), s->mean(), s->covariance()});
      const estimation::NetworkNode& own = v.actor->filter().node();
      at.push_back({own.id(), own.mean(), own.covariance()});
      topology[v.tick] = *v.topology;
      for (const auto& t : v.transfers) priors.push_back({v.tick, t});
    };
  }
};

double MeanRmse(const IpastMissionResult& r) {
  double s = 0.0;
  for (const EstimationPoint& e : r.estimation) s += e.rmse;
  return s / static_cast<double>(r.estimation.size());
}

struct ModeCase {
  EstimationMode mode;
  estimation::GraphKind graph;
};

class ConsensusRestartMission : public ::testing::TestWithParam<ModeCase> {};

TEST_P(ConsensusRestartMission, RestartedSensorsTakeTheCombinationOfTheirNeighboursEstimates) {
  // GIVEN the illustrative mission in a network mode, clean and with three sensor kills
  // (three sensors and the actor: on the ring, and with one ICF round, the nodes' estimates
  // differ, so the prior is not any one node's)
  config::Scenario sc =
      config::LoadScenario(std::string(IPAS_SOURCE_DIR) + "/configs/ipast_illustrative.yaml");
  sc.ipas.n_s = 3;
  sc.ipast.n_s = 3;
  Fixture f(sc);
  IpastOptions o = f.sc.ipast;
  o.network.mode = GetParam().mode;
  o.network.graph = GetParam().graph;
  o.network.rounds = 1;
  o.network.radius = kRadius;
  Watch cw;
  const IpastMissionResult clean = mission::RunInProcess(f.setup, o, nullptr, cw.Observer());
  ASSERT_TRUE(clean.state_transfers.empty());
  const std::vector<std::pair<int, int>> kills = {{0, 40}, {1, 100}, {0, 160}};
  IpastSetup setup = f.setup;
  for (const auto& [id, tick] : kills) {
    SensorFault k;
    k.sensor_id = id;
    k.tick = tick;
    setup.faults.push_back(k);
  }
  setup.sensor_restarts = 2;
  // WHEN it runs with the kills
  Watch w;
  const IpastMissionResult r = mission::RunInProcess(setup, o, nullptr, w.Observer());
  // THEN every kill is a restart and a state transfer at the kill tick, from the sensor's
  // neighbours in the previous step's graph (the actor's node when it had none)
  EXPECT_EQ(r.outcome, clean.outcome);
  EXPECT_TRUE(r.membership.empty());
  ASSERT_EQ(r.sensor_restarts.size(), kills.size());
  ASSERT_EQ(r.state_transfers.size(), kills.size());
  ASSERT_EQ(w.priors.size(), kills.size());
  const int n_s = f.sc.ipast.n_s;
  for (std::size_t i = 0; i < kills.size(); ++i) {
    const auto [id, tick] = kills[i];
    const StateTransfer& t = r.state_transfers[i];
    EXPECT_EQ(t.sensor_id, id);
    EXPECT_EQ(t.tick, tick);
    std::vector<int> want = w.topology.at(tick - 1).graph.Neighbours(id);
    if (want.empty()) want = {n_s};
    EXPECT_EQ(t.from, want) << "kill " << i;
    std::printf("kill %zu: sensor %d at tick %d takes the estimates of %zu node(s), node %d first\n",
                i, id, tick, t.from.size(), t.from.empty() ? -1 : t.from[0]);
    // AND the prior it took is the combination, computed here, of those nodes' estimates at
    // the end of the step before
    std::vector<NodeEstimate> given;
    for (int j : t.from) given.push_back(w.nodes.at(tick - 1).at(static_cast<std::size_t>(j)));
    Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(given[0].mean.size(), given[0].mean.size());
    Eigen::VectorXd mean = Eigen::VectorXd::Zero(given[0].mean.size());
    if (GetParam().mode == EstimationMode::kIcf) {
      Eigen::VectorXd jx = mean;
      for (const NodeEstimate& g : given) {
        cov += g.covariance.inverse();
        jx += g.covariance.inverse() * g.mean;
      }
      cov /= static_cast<double>(given.size());
      mean = cov.inverse() * (jx / static_cast<double>(given.size()));
      cov = cov.inverse().eval();
    } else {
      for (const NodeEstimate& g : given) {
        cov += g.covariance;
        mean += g.mean;
      }
      cov /= static_cast<double>(given.size());
      mean /= static_cast<double>(given.size());
    }
    EXPECT_EQ(w.priors[i].first, tick);
    EXPECT_EQ(w.priors[i].second.first, id);
    const NodeEstimate& prior = w.priors[i].second.second;
    const double scale = std::max(1.0, cov.cwiseAbs().maxCoeff());
    EXPECT_LT((prior.mean - mean).cwiseAbs().maxCoeff(), kPriorTol * std::max(1.0, mean.norm()))
        << "kill " << i;
    EXPECT_LT((prior.covariance - cov).cwiseAbs().maxCoeff(), kPriorTol * scale) << "kill " << i;
  }
  // AND the restarted sensor's estimate at the end of its kill tick is not the clean run's
  // (the transfer is not exact), but the actor's estimate stays as good within kRmseFactor
  for (const auto& [id, tick] : kills) {
    const NodeEstimate& got = w.nodes.at(tick).at(static_cast<std::size_t>(id));
    const NodeEstimate& was = cw.nodes.at(tick).at(static_cast<std::size_t>(id));
    EXPECT_GT((got.mean - was.mean).cwiseAbs().maxCoeff(), 0.0) << "sensor " << id << " tick " << tick;
  }
  ASSERT_EQ(r.estimation.size(), clean.estimation.size());
  double diff = 0.0;
  for (std::size_t k = 0; k < r.estimation.size(); ++k)
    diff = std::max(diff, std::abs(r.estimation[k].rmse - clean.estimation[k].rmse));
  std::printf("%s on %s: the actor's mean RMSE clean %.6f, with 3 restarts %.6f; largest "
              "per-tick gap %.3g\n",
              estimation::ModeName(GetParam().mode), estimation::GraphName(GetParam().graph),
              MeanRmse(clean), MeanRmse(r), diff);
  EXPECT_LT(MeanRmse(r), kRmseFactor * MeanRmse(clean));
  // AND the restarted nodes go on counting their messages where their predecessors stopped:
  // no tick sends fewer than none, and the ticks add up to the nodes' counts
  long sum = 0, total = 0;
  for (const EstimationPoint& e : r.estimation) {
    EXPECT_GE(e.messages, 0) << "tick " << e.tick;
    sum += e.messages;
  }
  for (long m : r.node_messages) total += m;
  EXPECT_EQ(sum, total);
}

INSTANTIATE_TEST_SUITE_P(
    Modes, ConsensusRestartMission,
    ::testing::Values(ModeCase{EstimationMode::kIcf, estimation::GraphKind::kRing},
                      ModeCase{EstimationMode::kKcf, estimation::GraphKind::kRing},
                      ModeCase{EstimationMode::kIcf, estimation::GraphKind::kDisk}),
    [](const ::testing::TestParamInfo<ModeCase>& i) {
      return std::string(estimation::ModeName(i.param.mode)) + "_" +
             estimation::GraphName(i.param.graph);
    });

}  // namespace
}  // namespace ipas
