#include "runtime/consensus_link.h"

#include <stdexcept>
#include <string>

#include "runtime/wire.h"
#include "transport/types.h"

namespace ipas::runtime {

namespace tr = ipas::transport;

ConsensusLink::ConsensusLink(const tr::Participant& part, int self, int n_nodes,
                             estimation::EstimationMode mode, int n_p)
    : mode_(mode), n_p_(n_p), inbox_(part, tr::ConsensusTopic(self), tr::kConsensusReaderProfile) {
  if (n_p > kMaxWireNp)
    throw std::invalid_argument("estimation.mode " + std::string(estimation::ModeName(mode)) +
                                " over DDS carries N_P <= " + std::to_string(kMaxWireNp) +
                                ", this scenario has N_P = " + std::to_string(n_p));
  for (int j = 0; j < n_nodes; ++j)
    out_.push_back(j == self ? nullptr
                             : std::make_unique<tr::Writer<msg::ConsensusMessage>>(
                                   part, tr::ConsensusTopic(j), tr::kConsensusWriterProfile));
}

bool ConsensusLink::WaitForPeers(double wait_s) {
  for (auto& w : out_)
    if (w && !w->WaitForMatched(1, std::chrono::duration<double>(wait_s))) return false;
  return true;
}

void ConsensusLink::WaitForAcknowledgments(double bound_s) {
  const auto until = std::chrono::steady_clock::now() +
                     std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                         std::chrono::duration<double>(bound_s));
  for (auto& w : out_) {
    if (!w) continue;
    const auto left = until - std::chrono::steady_clock::now();
    if (left <= left.zero()) return;
    w->WaitForAcknowledgments(left);
  }
}

bool ConsensusLink::Send(int to, const mission::ConsensusEnvelope& m) {
  return out_.at(static_cast<std::size_t>(to))->Write(ToWire(m));
}

std::optional<mission::ConsensusEnvelope> ConsensusLink::Take() {
  std::optional<msg::ConsensusMessage> w = std::move(held_);
  held_.reset();
  if (!w) w = inbox_.Take(std::chrono::milliseconds(0));
  if (!w) return std::nullopt;
  return FromWire(*w, mode_, n_p_);
}

bool ConsensusLink::Await(std::chrono::milliseconds slice) {
  if (!held_) held_ = inbox_.Take(slice);
  return held_.has_value();
}

}  // namespace ipas::runtime
