#include "mission/consensus_step.h"

#include <algorithm>

namespace ipas::mission {

namespace est = ipas::estimation;

void NetworkView::Apply(const TickDone& d) {
  for (const SensorCommand& c : d.commands)
    if (c.sensor_id >= 0 && c.sensor_id < static_cast<int>(sensor_vertex.size()) &&
        c.target_vertex != kStandDown)
      sensor_vertex[c.sensor_id] = c.target_vertex;
}

est::NetworkTopology StepTopology(const est::NetworkOptions& options, const StaticProblem& problem,
                                  const NetworkView& view, int actor_vertex) {
  return est::BuildTopology(options, NetworkPositions(problem, view.sensor_vertex, actor_vertex));
}

void ConsensusStep::Begin(est::NetworkNode* node, const est::LocalMeasurement& m,
                          const est::NetworkTopology& topology) {
  const est::NetworkTopology::Links links = topology.LinksOf(self_);
  node->BeginStep(m, links);
  measurement_ = m;
  topology_ = topology;
  node_ = node;
  nbrs_ = links.weights.neighbours;
  round_ = 0;
  step_ = -1;
  published_ = false;
  got_.clear();
}

bool ConsensusStep::Advance(ConsensusPort& port) {
  while (node_ && round_ < node_->Rounds()) {
    if (!published_) {
      if (node_->Publishes()) {
        const est::NetworkMessage out = node_->Publish();
        ++moves_;
        step_ = out.mode == est::EstimationMode::kIcf ? out.icf.step : out.kcf.step;
        const int round = out.mode == est::EstimationMode::kIcf ? round_ : 0;
        for (int j : nbrs_) {
          if (!port.Send(j, {self_, j, step_, round, out})) {
            failure_ = "cannot write a consensus message";
            return false;
          }
        }
      }
      published_ = true;
      got_.clear();
      // Only a node without neighbours publishes nothing; one with neighbours knows its step.
      const auto it = early_.find({step_, node_->mode() == est::EstimationMode::kIcf ? round_ : 0});
      if (!nbrs_.empty() && it != early_.end()) {
        for (est::NetworkMessage& e : it->second) got_.push_back(std::move(e));
        early_.erase(it);
      }
    }
    const std::pair<int, int> want{step_, node_->mode() == est::EstimationMode::kIcf ? round_ : 0};
    while (got_.size() < nbrs_.size()) {
      std::optional<ConsensusEnvelope> w = port.Take();
      if (!w) return false;
      ++moves_;
      if (!w->message || w->to != self_) {
        ++dropped_;
        continue;
      }
      const std::pair<int, int> key{w->step, w->round};
      if (key == want) {
        if (std::binary_search(nbrs_.begin(), nbrs_.end(), w->from)) {
          got_.push_back(std::move(*w->message));
        } else {
          ++dropped_;
        }
      } else if (key > want) {
        early_[key].push_back(std::move(*w->message));  // a neighbour already a round ahead
      } else {
        ++dropped_;  // stale
      }
    }
    node_->Receive(std::move(got_));
    got_.clear();
    published_ = false;
    ++round_;
  }
  if (node_) node_->FinishStep();
  node_ = nullptr;
  return true;
}

std::string ConsensusStep::Missing() const {
  return "consensus messages missing (step " + std::to_string(step_) + ", round " +
         std::to_string(round_) + ": " + std::to_string(got_.size()) + " of " +
         std::to_string(nbrs_.size()) + ")";
}

}  // namespace ipas::mission
