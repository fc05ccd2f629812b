// The consensus wire's state-transfer samples (runtime/wire.h): a request and a reply survive
// the round trip; a malformed one (numbers in a request, a reply of the wrong size or with a
// non-finite number, an unknown kind) is read as nothing the node can use, and ConsensusStep
// drops and counts it.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mission/consensus_step.h"
#include "mission/memory_ports.h"
#include "runtime/wire.h"

namespace ipas {
namespace {

using estimation::EstimationMode;
using mission::ConsensusKind;

constexpr int kNp = 3;

estimation::NodeEstimate Sample() {
  Eigen::MatrixXd p(kNp, kNp);
  p << 2.0, 0.1, 0.2, 0.1, 3.0, 0.3, 0.2, 0.3, 4.0;
  return {2, Eigen::Vector3d(1.5, -2.0, 0.25), p};
}

TEST(ConsensusWire, AStateRequestAndReplyRoundTrip) {
  const mission::ConsensusEnvelope req{1, 2, 41, 0, std::nullopt, ConsensusKind::kStateRequest,
                                       std::nullopt};
  const mission::ConsensusEnvelope r = runtime::FromWire(runtime::ToWire(req), EstimationMode::kIcf, kNp);
  EXPECT_EQ(r.kind, ConsensusKind::kStateRequest);
  EXPECT_EQ(r.from, 1);
  EXPECT_EQ(r.to, 2);
  EXPECT_EQ(r.step, 41);
  EXPECT_FALSE(r.message);
  const mission::ConsensusEnvelope rep{2, 1, 41, 0, std::nullopt, ConsensusKind::kStateReply,
                                       Sample()};
  for (EstimationMode mode : {EstimationMode::kIcf, EstimationMode::kKcf}) {
    const mission::ConsensusEnvelope b = runtime::FromWire(runtime::ToWire(rep), mode, kNp);
    EXPECT_EQ(b.kind, ConsensusKind::kStateReply);
    ASSERT_TRUE(b.estimate);
    EXPECT_EQ(b.estimate->mean, Sample().mean);
    EXPECT_EQ(b.estimate->covariance, Sample().covariance);  // exactly: symmetric, packed upper
    EXPECT_EQ(b.step, 41);
  }
}

// The word that the last step is finished: no numbers; one with numbers is to nobody.
TEST(ConsensusWire, AFinishRoundTripsAndOneWithNumbersIsNobodys) {
  const mission::ConsensusEnvelope fin{3, 0, 214, 0, std::nullopt, ConsensusKind::kFinished,
                                       std::nullopt};
  msg::ConsensusMessage w = runtime::ToWire(fin);
  EXPECT_EQ(w.kind(), msg::CONSENSUS_FINISHED);
  for (EstimationMode mode : {EstimationMode::kIcf, EstimationMode::kKcf}) {
    const mission::ConsensusEnvelope r = runtime::FromWire(w, mode, kNp);
    EXPECT_EQ(r.kind, ConsensusKind::kFinished);
    EXPECT_EQ(r.from, 3);
    EXPECT_EQ(r.to, 0);
    EXPECT_EQ(r.step, 214);
    EXPECT_FALSE(r.message);
    EXPECT_FALSE(r.estimate);
  }
  w.matrix({1.0});
  EXPECT_EQ(runtime::FromWire(w, EstimationMode::kIcf, kNp).to, -1);
}

TEST(ConsensusWire, MalformedStateSamplesAreDroppedAndCounted) {
  const mission::ConsensusEnvelope rep{0, 1, 5, 0, std::nullopt, ConsensusKind::kStateReply,
                                       Sample()};
  msg::ConsensusMessage wrong_size = runtime::ToWire(rep);
  msg::ConsensusMessage non_finite = wrong_size;
  non_finite.vec_a()[1] = std::numeric_limits<double>::quiet_NaN();
  msg::ConsensusMessage request_with_numbers = runtime::ToWire(
      {0, 1, 5, 0, std::nullopt, ConsensusKind::kStateRequest, std::nullopt});
  request_with_numbers.vec_a({1.0});
  msg::ConsensusMessage unknown = wrong_size;
  unknown.kind(static_cast<msg::ConsensusKind>(9));
  // A node waiting for node 0's estimate of the end of step 5 (node 1) takes none of them.
  const IpastOptions o;
  estimation::NetworkOptions net;
  net.mode = EstimationMode::kKcf;
  estimation::LinearModel model;
  model.a = Eigen::MatrixXd::Identity(kNp, kNp);
  model.q = 0.01 * Eigen::MatrixXd::Identity(kNp, kNp);
  estimation::NetworkNode node(1, net, model, o.lambda_0);
  std::vector<mission::memory::Queue<mission::ConsensusEnvelope>> inbox(2);
  mission::memory::Consensus port(&inbox, 1);
  mission::ConsensusStep step(1);
  step.BeginTransfer(&node, 5, {0});
  EXPECT_FALSE(step.AdvanceTransfer(port));
  ASSERT_TRUE(inbox[0].Take());  // its request
  inbox[1].Push(runtime::FromWire(wrong_size, EstimationMode::kKcf, kNp + 1));
  inbox[1].Push(runtime::FromWire(non_finite, EstimationMode::kKcf, kNp));
  inbox[1].Push(runtime::FromWire(request_with_numbers, EstimationMode::kKcf, kNp));
  inbox[1].Push(runtime::FromWire(unknown, EstimationMode::kKcf, kNp));
  EXPECT_FALSE(step.AdvanceTransfer(port));
  EXPECT_EQ(step.dropped(), 4);
  EXPECT_TRUE(inbox[0].Take() == std::nullopt);  // the request with numbers got no answer
  // The genuine reply completes the transfer.
  inbox[1].Push(runtime::FromWire(runtime::ToWire(rep), EstimationMode::kKcf, kNp));
  EXPECT_TRUE(step.AdvanceTransfer(port));
  EXPECT_EQ(node.steps(), 6);
  EXPECT_EQ(node.mean(), Sample().mean);
}

}  // namespace
}  // namespace ipas
