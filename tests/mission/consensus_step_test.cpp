// ConsensusStep between three nodes over memory queues (mission/consensus_step.h): after the
// mission's last step a node leaves only once every neighbour has said it finished that step;
// a copy of a round's message (a durable history given again to a reader matched anew) is taken
// once. Checked against estimation::RunNetworkStep on fresh nodes (the in-process order).
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "estimation/network.h"
#include "mission/consensus_step.h"
#include "mission/memory_ports.h"

namespace ipas {
namespace {

using estimation::EstimationMode;
using mission::ConsensusKind;

constexpr int kNp = 3;
constexpr int kNodes = 3;

estimation::LinearModel Model() {
  estimation::LinearModel m;
  m.a = Eigen::MatrixXd::Identity(kNp, kNp);
  m.q = 0.01 * Eigen::MatrixXd::Identity(kNp, kNp);
  return m;
}

// Node i measures parameter i once, y = i + 1: a step that combined the wrong messages would
// end with other numbers.
estimation::LocalMeasurement Measurement(int i) {
  estimation::LocalMeasurement z;
  z.h = Eigen::MatrixXd::Zero(1, kNp);
  z.h(0, i) = 1.0;
  z.y = Eigen::VectorXd::Constant(1, i + 1.0);
  z.sigma = 0.1;
  return z;
}

// Three nodes, every one the others' neighbour, each with its ConsensusStep and its inbox.
struct Net {
  explicit Net(EstimationMode mode) : inbox(kNodes) {
    options.mode = mode;
    options.rounds = 2;
    options.graph = estimation::GraphKind::kComplete;
    topology = estimation::BuildTopology(
        options, {Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1)});
    for (int i = 0; i < kNodes; ++i) {
      nodes.push_back(std::make_unique<estimation::NetworkNode>(i, options, Model(), 1000.0));
      ports.push_back(std::make_unique<mission::memory::Consensus>(&inbox, i));
      steps.emplace_back(i);
    }
  }
  void Begin() {
    for (int i = 0; i < kNodes; ++i) {
      nodes[i]->Predict();
      steps[i].Begin(nodes[i].get(), Measurement(i), topology);
    }
  }
  // The same step on fresh nodes, in the in-process order.
  std::vector<std::unique_ptr<estimation::NetworkNode>> Reference() const {
    std::vector<std::unique_ptr<estimation::NetworkNode>> ref;
    std::vector<estimation::NetworkNode*> raw;
    std::vector<estimation::LocalMeasurement> z;
    for (int i = 0; i < kNodes; ++i) {
      ref.push_back(std::make_unique<estimation::NetworkNode>(i, options, Model(), 1000.0));
      ref.back()->Predict();
      raw.push_back(ref.back().get());
      z.push_back(Measurement(i));
    }
    estimation::RunNetworkStep(topology, raw, z);
    return ref;
  }
  estimation::NetworkOptions options;
  estimation::NetworkTopology topology;
  std::vector<mission::memory::Queue<mission::ConsensusEnvelope>> inbox;
  std::vector<std::unique_ptr<estimation::NetworkNode>> nodes;
  std::vector<std::unique_ptr<mission::memory::Consensus>> ports;
  std::vector<mission::ConsensusStep> steps;
};

TEST(ConsensusFinish, ANodeLeavesOnlyOnceEveryNeighbourHasSaidItFinishedTheLastStep) {
  for (EstimationMode mode : {EstimationMode::kIcf, EstimationMode::kKcf}) {
    SCOPED_TRACE(estimation::ModeName(mode));
    Net n(mode);
    n.Begin();
    // GIVEN the step advanced node by node; each node, once it has finished the step, says so.
    std::vector<int> order;
    std::vector<bool> left(kNodes, false);
    std::string first_missing;
    for (int pass = 0; pass < 10 && order.size() < kNodes; ++pass) {
      for (int i = 0; i < kNodes; ++i) {
        if (std::find(order.begin(), order.end(), i) != order.end()) continue;
        if (!n.steps[i].Advance(*n.ports[i])) continue;
        order.push_back(i);
        left[i] = n.steps[i].Finish(*n.ports[i]);
        if (order.size() == 1) first_missing = n.steps[i].MissingFinish();
      }
    }
    ASSERT_EQ(order.size(), static_cast<std::size_t>(kNodes));
    // WHEN the first to finish has said so, it still waits for both others.
    const int first = order.front();
    EXPECT_FALSE(left[first]);
    std::string others;
    for (int i = 0; i < kNodes; ++i)
      if (i != first) others += (others.empty() ? "" : ", ") + std::to_string(i);
    EXPECT_EQ(first_missing, "the word of node(s) " + others + " that they finished step 0");
    // The last one had everyone's word already (some taken in its step, before it finished).
    EXPECT_TRUE(left[order.back()]);
    // THEN once every node has said it, everyone may leave; nothing was dropped.
    for (int i = 0; i < kNodes; ++i) EXPECT_TRUE(n.steps[i].Finish(*n.ports[i]));
    for (int i = 0; i < kNodes; ++i) {
      EXPECT_EQ(n.steps[i].dropped(), 0);
      EXPECT_TRUE(n.inbox[i].Take() == std::nullopt);
    }
    const auto ref = n.Reference();
    for (int i = 0; i < kNodes; ++i) EXPECT_EQ(n.nodes[i]->mean(), ref[i]->mean());
  }
}

// What a node that waits says it waits for: the neighbours whose word has not come.
TEST(ConsensusFinish, TheWaitNamesTheNeighboursThatHaveNotSaidTheyFinished) {
  Net n(EstimationMode::kKcf);
  n.Begin();
  for (int i = 0; i < kNodes; ++i) n.steps[i].Advance(*n.ports[i]);
  ASSERT_TRUE(n.steps[0].Advance(*n.ports[0]));
  EXPECT_FALSE(n.steps[0].Finish(*n.ports[0]));
  EXPECT_EQ(n.steps[0].MissingFinish(), "the word of node(s) 1, 2 that they finished step 0");
  ASSERT_TRUE(n.steps[2].Advance(*n.ports[2]));
  EXPECT_FALSE(n.steps[2].Finish(*n.ports[2]));
  EXPECT_FALSE(n.steps[0].Finish(*n.ports[0]));
  EXPECT_EQ(n.steps[0].MissingFinish(), "the word of node(s) 1 that they finished step 0");
  // Another node's word, or one of another step, is not this neighbour's.
  n.inbox[0].Push({1, 0, 7, 0, std::nullopt, ConsensusKind::kFinished, std::nullopt});
  n.inbox[0].Push({1, 2, 0, 0, std::nullopt, ConsensusKind::kFinished, std::nullopt});
  EXPECT_FALSE(n.steps[0].Finish(*n.ports[0]));
  EXPECT_EQ(n.steps[0].dropped(), 1);  // addressed to node 2
}

TEST(ConsensusFinish, ANodeThatSentNothingInTheStepLeavesAtOnce) {
  Net n(EstimationMode::kLocal);
  n.Begin();
  for (int i = 0; i < kNodes; ++i) {
    ASSERT_TRUE(n.steps[i].Advance(*n.ports[i]));
    EXPECT_TRUE(n.steps[i].Finish(*n.ports[i]));
  }
  for (int i = 0; i < kNodes; ++i) EXPECT_TRUE(n.inbox[i].Take() == std::nullopt);
}

TEST(ConsensusRound, ACopyOfARoundMessageIsTakenOnce) {
  for (EstimationMode mode : {EstimationMode::kIcf, EstimationMode::kKcf}) {
    SCOPED_TRACE(estimation::ModeName(mode));
    Net n(mode);
    n.Begin();
    // GIVEN node 0's first message in node 2's inbox twice, before node 1's.
    EXPECT_FALSE(n.steps[0].Advance(*n.ports[0]));
    std::optional<mission::ConsensusEnvelope> m = n.inbox[2].Take();
    ASSERT_TRUE(m && m->kind == ConsensusKind::kRound && m->from == 0);
    n.inbox[2].Push(*m);
    n.inbox[2].Push(*m);
    // WHEN node 2 takes them: the copy is dropped and node 2 still waits for node 1.
    EXPECT_FALSE(n.steps[2].Advance(*n.ports[2]));
    EXPECT_EQ(n.steps[2].dropped(), 1);
    EXPECT_NE(n.steps[2].Missing().find("1 of 2"), std::string::npos) << n.steps[2].Missing();
    // A copy that comes once the round is over is stale: dropped.
    n.inbox[2].Push(*m);
    for (int pass = 0; pass < 4; ++pass)
      for (int i = 0; i < kNodes; ++i) n.steps[i].Advance(*n.ports[i]);
    for (int i = 0; i < kNodes; ++i) ASSERT_EQ(n.nodes[i]->steps(), 1);
    EXPECT_EQ(n.steps[2].dropped(), 2);
    // THEN every node ends the step as the in-process order does, to the bit.
    const auto ref = n.Reference();
    for (int i = 0; i < kNodes; ++i) {
      EXPECT_EQ(n.nodes[i]->mean(), ref[i]->mean());
      EXPECT_EQ(n.nodes[i]->covariance(), ref[i]->covariance());
    }
  }
}

}  // namespace
}  // namespace ipas
