// One network node's side of decentralized estimation (estimation.mode icf | kcf | local), the
// same in every engine (docs/PROTOCOL.md, Consensus): per filter step the node predicts, builds
// the step's graph from where every node is (NetworkView: s_0, then every tick-done's
// commands, and the actor's vertex), begins the step with its own measurement, and runs the
// rounds: publish to this step's neighbours, take theirs of the same step and round (a message
// from a round ahead is kept for later; a stale one, one from a non-neighbour, one addressed to
// another node or a malformed one is dropped and counted), receive; then finishes the step.
// Pure: core only; the messages go through a ConsensusPort.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "estimation/network.h"
#include "mission/ports.h"

namespace ipas::mission {

// Every node's view of where the network's nodes are.
struct NetworkView {
  std::vector<int> sensor_vertex;
  void Apply(const TickDone& d);
};

class ConsensusStep {
 public:
  explicit ConsensusStep(int self) : self_(self) {}
  // Predicts `node`, then begins its step with measurement m on the topology of `options` over
  // `view` and the actor's vertex.
  void Begin(estimation::NetworkNode* node, const estimation::LocalMeasurement& m,
             const estimation::NetworkTopology& topology);
  bool active() const { return node_ != nullptr; }
  // As far as the port's messages allow. true: the step is finished (FinishStep ran). false:
  // waiting for messages (Missing() says which), or a message could not be written (failure()).
  bool Advance(ConsensusPort& port);
  std::string Missing() const;
  const std::string& failure() const { return failure_; }
  long dropped() const { return dropped_; }
  // Messages sent and taken so far (the in-process engine's measure of progress).
  long moves() const { return moves_; }
  // The wait's key: one per (step, round).
  long key() const { return static_cast<long>(step_) * 1000 + round_; }
  // What the last step began with (observers).
  const estimation::LocalMeasurement& measurement() const { return measurement_; }
  const estimation::NetworkTopology& topology() const { return topology_; }

 private:
  int self_;
  estimation::NetworkNode* node_ = nullptr;
  std::vector<int> nbrs_;
  int round_ = 0, step_ = -1;
  bool published_ = false;
  std::vector<estimation::NetworkMessage> got_;
  std::map<std::pair<int, int>, std::vector<estimation::NetworkMessage>> early_;
  long dropped_ = 0, moves_ = 0;
  std::string failure_;
  estimation::LocalMeasurement measurement_;
  estimation::NetworkTopology topology_;
};

// The step's measurement and topology for node `self`, from its view (the sensors' vertices)
// and the actor's vertex.
estimation::NetworkTopology StepTopology(const estimation::NetworkOptions& options,
                                         const StaticProblem& problem, const NetworkView& view,
                                         int actor_vertex);

}  // namespace ipas::mission
