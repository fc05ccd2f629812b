// One network node's consensus traffic over DDS: its inbox ipas/consensus/<self> and a writer to
// every other node's inbox (the mission::ConsensusPort of a process). Which messages a step
// takes is the core's decision (mission/consensus_step.h).
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <vector>

#include "estimation/network.h"
#include "idl/consensus_message.h"
#include "mission/ports.h"
#include "transport/participant.h"
#include "transport/reader.h"
#include "transport/writer.h"

namespace ipas::runtime {

class ConsensusLink final : public mission::ConsensusPort {
 public:
  // Throws std::invalid_argument when N_P is above the wire's bound.
  ConsensusLink(const transport::Participant& part, int self, int n_nodes,
                estimation::EstimationMode mode, int n_p);
  bool WaitForPeers(double wait_s);
  // Leaving: waits, at most `bound_s` in all, until every peer acknowledged what this node sent
  // (a node that left at once could take its last round's messages with it).
  void WaitForAcknowledgments(double bound_s);
  bool Send(int to, const mission::ConsensusEnvelope& m) override;
  std::optional<mission::ConsensusEnvelope> Take() override;
  // Blocks up to `slice` for a message (kept for the next Take).
  bool Await(std::chrono::milliseconds slice);
  std::size_t queued() const { return inbox_.queued() + (held_ ? 1 : 0); }

 private:
  estimation::EstimationMode mode_;
  int n_p_;
  transport::Reader<msg::ConsensusMessage> inbox_;
  std::vector<std::unique_ptr<transport::Writer<msg::ConsensusMessage>>> out_;
  std::optional<msg::ConsensusMessage> held_;
};

}  // namespace ipas::runtime
