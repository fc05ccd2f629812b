// In-memory ports for the in-process engine: a queue per input, the actor's durable report
// history (a restarted actor is given it again, as Fast DDS's TRANSIENT_LOCAL history gives it
// to a restarted process) and an in-memory journal. Pure: core only.
#pragma once

#include <deque>
#include <optional>
#include <vector>

#include "ipas/actor_journal.h"
#include "mission/ports.h"

namespace ipas::mission::memory {

template <class T>
class Queue {
 public:
  void Push(const T& x) { q_.push_back(x); }
  std::optional<T> Take() {
    if (q_.empty()) return std::nullopt;
    T x = std::move(q_.front());
    q_.pop_front();
    return x;
  }

 private:
  std::deque<T> q_;
};

class Consensus final : public ConsensusPort {
 public:
  explicit Consensus(std::vector<Queue<ConsensusEnvelope>>* inboxes, int self)
      : inboxes_(inboxes), self_(self) {}
  bool Send(int to, const ConsensusEnvelope& m) override {
    (*inboxes_)[to].Push(m);
    return true;
  }
  std::optional<ConsensusEnvelope> Take() override { return (*inboxes_)[self_].Take(); }

 private:
  std::vector<Queue<ConsensusEnvelope>>* inboxes_;
  int self_;
};

class Journal final : public JournalPort {
 public:
  void Create(const JournalHeader& h) override {
    contents_ = {};
    contents_.header = h;
    state_ = {};
  }
  JournalContents Read(const JournalHeader&, ActorCheckpoint* state) override {
    *state = state_;
    return contents_;
  }
  void Reopen() override {}
  void AppendTick(const JournalTick& t) override { contents_.ticks.push_back(t); }
  void AppendFault(const JournalFault& f) override { contents_.faults.push_back(f); }
  void WriteState(const ActorCheckpoint& c) override { state_ = c; }

 private:
  JournalContents contents_;
  ActorCheckpoint state_;
};


}  // namespace ipas::mission::memory
