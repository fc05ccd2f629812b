// The actor's schedule (docs/PROTOCOL.md, Lockstep and Membership), the same in the in-process
// engine and in its DDS process. Lockstep, at tick k: take every live sensor's report of tick k
// (each checked, and taken at most once by its sequence number); a live sensor without one
// within the bound is lost, a lost one that reports again is back; an injected actor fault
// strikes; the node runs the tick (Appendix C) and its state is journaled (checkpoints); the new
// plans and the tick-done go out; in a network mode the tick's consensus step runs; the tick's
// timeline point is recorded. Realtime: tick k is processed when the clock passes it, with the
// reports that came by then (later ones land at the next tick). A resumed actor first replays
// its journal and checks the result against its checkpoint (actor_journal.h).
// Pure: core only; the world is behind ActorPorts.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ipas/actor_journal.h"
#include "mission/actor_core.h"
#include "mission/consensus_step.h"
#include "mission/inbound.h"
#include "mission/ports.h"
#include "mission/sensor_role.h"
#include "mission/setup.h"

namespace ipas::mission {

struct ActorRoleOptions : RoleOptions {
  bool resume = false;           // rebuild the state from the journal first
  std::string checkpoint_where;  // for messages: where the journal is
};

// The actor's state file is rewritten every this many ticks (and at the end).
inline constexpr int kStateEvery = 25;

JournalHeader MissionJournalHeader(const MissionSetup& m);

class ActorRole {
 public:
  ActorRole(const MissionSetup& m, ActorPorts& ports, const ActorRoleOptions& options,
            const std::vector<int>* watch = nullptr);
  Progress Advance();
  void WaitEnded(WaitEnd why, Peer who);
  const std::string& failure() const { return failure_; }
  bool killed() const { return killed_; }  // an injected kill struck (in process)

  // After the end.
  const ActorOutcome& outcome() const { return outcome_; }
  int last_tick() const { return last_; }
  int published() const { return static_cast<int>(published_); }
  int late_reports() const { return late_; }
  const std::vector<double>& compute_us() const { return compute_us_; }
  // Per journaled tick: the wall time of its checkpoint (the journal line, on the disk, and every
  // kStateEvery ticks the state file), which the tick's outputs wait for.
  const std::vector<double>& checkpoint_us() const { return checkpoint_us_; }
  const Inbound& inbound() const { return in_; }
  const ReportLedger& ledger() const { return ledger_; }
  long consensus_dropped() const { return step_.dropped(); }
  const ConsensusStep& consensus() const { return step_; }
  // The tick being worked on, the actor core (observers, tests).
  int tick() const { return k_; }
  // Ticks whose timeline point is recorded (the tick's estimate is final).
  int ticks_ended() const { return ended_; }
  ActorCore& core() { return *core_; }
  const ActorCore& core() const { return *core_; }
  // Steps taken and messages moved (the in-process engine's measure of progress).
  long progress() const { return progress_ + step_.moves(); }

 private:
  enum class Phase { kResume, kReports, kRtClock, kFault, kTick, kConsensus, kFinish, kEnd, kDone };
  Progress Fail(const std::string& why);
  std::optional<Progress> Step();
  std::optional<Progress> RealtimeClock();
  std::optional<Progress> Faults();
  std::optional<Progress> EndTick();
  bool Resume();
  void TakeLockstepReports();
  void TakeRealtimeReports();
  bool Complete() const;
  bool Have(int id) const;
  void Membership();
  void RunTick();
  bool Publish(int tick, const TickDone& d);
  TickDone MakeTickDone(int tick, const ActorStep& step, bool is_done) const;
  void Finish();
  void UpdateLapsed();
  bool MayRestart(int id) const;  // faults.sensor_restarts not yet used up by sensor id
  double ReportBound() const;
  bool Timed() const { return m_.faults_present && k_ > 0; }

  const MissionSetup& m_;
  ActorPorts& ports_;
  ActorRoleOptions options_;
  std::unique_ptr<ActorCore> core_;
  JournalPort* journal_ = nullptr;
  Inbound in_;
  ReportLedger ledger_;
  Phase phase_;
  int k_ = 0, last_ = 0, ended_ = 0;
  bool done_ = false, clock_stopped_ = false, killed_ = false;
  std::map<int, std::vector<SensorReport>> pending_;  // reports by tick
  std::vector<std::optional<long>> sensor_writer_;    // the writer each sensor's reports came from
  std::vector<bool> lapsed_;
  std::vector<MembershipChange> changes_;             // this tick's, for the journal
  std::vector<JournalFault> journaled_faults_;
  std::vector<StateTransfer> transfers_;
  TickDone done_msg_;
  std::size_t published_ = 0;
  int late_ = 0;
  std::vector<double> compute_us_;
  std::vector<double> checkpoint_us_;
  NetworkView view_;
  ConsensusStep step_;
  ActorOutcome outcome_;
  long progress_ = 0;
  std::string failure_;
};

}  // namespace ipas::mission
