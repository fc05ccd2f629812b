// The field simulator's schedule (docs/PROTOCOL.md, Lockstep): truth, clock master and
// referee, the same in the in-process engine and in its DDS process. Lockstep, one tick ahead:
// tick k+1's truth samples go out (from the commands known so far) before tick k's tick-done is
// taken; the sensors that tick-done commands get a revised sample of tick k+1. After the last
// tick: the stop tick, then every plan the actor published is scored. Realtime: ticks follow
// the wall clock and nobody waits. A sensor the latest tick-done lists as dropped is written
// nothing; one that leaves the list gets its next sample as a revised one. Pure: core only; the
// world is behind FieldPorts.
#pragma once

#include <map>
#include <optional>
#include <memory>
#include <string>
#include <vector>

#include "mission/inbound.h"
#include "mission/ports.h"
#include "mission/sensor_role.h"
#include "mission/setup.h"
#include "mission/truth.h"

namespace ipas::mission {

class FieldRole {
 public:
  FieldRole(const MissionSetup& m, FieldPorts& ports, const RoleOptions& options);
  Progress Advance();
  void WaitEnded(WaitEnd why, Peer who);
  const std::string& failure() const { return failure_; }
  // After the end: the referee's scores, the last tick, the plans scored.
  const RefereeScores& scores() const { return scores_; }
  int last_tick() const { return last_; }
  int plans_scored() const { return static_cast<int>(plans_.size()); }
  const Inbound& inbound() const { return in_; }
  const Truth& truth() const { return *truth_; }
  // Truth samples written to each sensor (revised ones included), and those not written to a
  // dropped sensor.
  const std::vector<long>& written() const { return written_; }
  long withheld() const { return withheld_; }
  long progress() const { return progress_; }

 private:
  enum class Phase { kStart, kAdvance, kTickDone, kRtSleep, kRtTick, kStop, kPlans, kDone };
  Progress Fail(const std::string& why);
  std::optional<Progress> Step();
  std::optional<Progress> LockstepTickDone();
  std::optional<Progress> RealtimeTick();
  std::optional<Progress> Plans();
  void NextTick(Phase next);
  // Writes s its sample of `tick` unless it is dropped.
  bool SendTruth(const SensorNode& s, int tick, bool revised);
  void Apply(const TickDone& d);
  void KeepPlans();

  const MissionSetup& m_;
  FieldPorts& ports_;
  RoleOptions options_;
  std::unique_ptr<Truth> truth_;
  std::vector<SensorNode> shadow_;  // where each sensor is, advanced by the same commands
  // Dropped by the latest tick-done, and by the one before it.
  std::vector<bool> dropped_, was_dropped_;
  std::vector<long> written_;
  long withheld_ = 0;
  std::map<int, PlanRecord> plans_;
  Inbound in_;
  Phase phase_ = Phase::kStart;
  int k_ = 0, last_ = 0, n_plans_ = 0;
  bool actor_done_ = false, final_count_ = false;
  RefereeScores scores_;
  long progress_ = 0;
  std::string failure_;
};

}  // namespace ipas::mission
