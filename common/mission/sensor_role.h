// The sensor agent's schedule (docs/PROTOCOL.md, Lockstep): one per sensor, the same in the
// in-process engine and in its DDS process. Lockstep, at tick k: take tick k-1's tick-done (its
// commands for this sensor apply; in a network mode tick k-1's consensus step runs first), an
// injected fault strikes, take tick k's truth sample (the revised one when the tick-done
// commanded this sensor, or tick k-2's dropped it and tick k-1's took it back), report. A sensor
// tick k-1's tick-done lists as dropped gets no sample of tick k: it reports its presence (no
// measurement) so that the actor can take it back. Realtime: report whatever tick the field is
// at; commands
// apply as they come. Pure: core only; the world is behind SensorPorts.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "mission/consensus_step.h"
#include "mission/inbound.h"
#include "mission/ports.h"
#include "mission/sensor_checkpoint.h"
#include "mission/setup.h"

namespace ipas::mission {

struct RoleOptions {
  double wait_s = 20.0;       // the bound on a wait for a peer
  bool realtime = false;
  double actor_grace_s = 3.0;  // the actor is gone after this long without liveliness
  int incarnation = 0;         // a sensor: 0, or K for its K-th restart (faults.sensor_restarts)
};

// A rejoining sensor asks again for the estimates it has not been given after this long.
inline constexpr double kTransferAskEvery_s = 0.5;

class SensorRole {
 public:
  // `node`: the sensor as tick 0 finds it (MissionSetup::Sensors()[id]). `resume`: a restarted
  // sensor (lockstep) continues from its predecessor's checkpoint: at that tick's truth sample,
  // the tick's faults already struck; in a network mode (icf | kcf) it first takes its filter's
  // prior from its sources by state transfer (ConsensusStep::BeginTransfer). Throws
  // std::logic_error for a resume in realtime or local mode, std::runtime_error for a
  // checkpoint that does not fit the mission.
  SensorRole(const MissionSetup& m, SensorNode node, SensorPorts& ports, const RoleOptions& options,
             const SensorCheckpoint* resume = nullptr);
  // Runs as far as the ports allow.
  Progress Advance();
  // A wait ended without its input: the sensor gives up (failure()).
  void WaitEnded(WaitEnd why, Peer who);
  const std::string& failure() const { return failure_; }
  bool killed() const { return killed_; }  // an injected kill struck (in process)
  // Counters for the log line at the end.
  int reports() const { return reports_; }
  int measurements() const { return measurements_; }
  int skipped() const { return skipped_; }
  int presence_reports() const { return presence_reports_; }  // sent while dropped
  int resumed_at() const { return resumed_at_; }  // the checkpoint's tick (-1: not resumed)
  const Inbound& inbound() const { return in_; }
  const estimation::NetworkNode* filter() const { return filter_.get(); }
  const ConsensusStep& consensus() const { return step_; }
  int id() const { return id_; }
  // Steps taken and messages moved (the in-process engine's measure of progress).
  long progress() const { return progress_ + step_.moves(); }

 private:
  enum class Phase {
    kTickDone, kConsensus, kApply, kFault, kTransfer, kTruth, kRealtime, kFinish, kDone
  };
  Progress Fail(const std::string& why);
  std::optional<Progress> Step();
  std::optional<Progress> TakeTickDone();
  std::optional<Progress> Faults();
  std::optional<Progress> TakeTruth();
  Progress Realtime();
  std::optional<Progress> Transfer();
  void Report(int tick, double c);
  void SaveCheckpoint(SensorCheckpointPort& port) const;

  const MissionSetup& m_;
  int id_;
  SensorPorts& ports_;
  RoleOptions options_;
  SensorNode node_;
  Inbound in_;
  Phase phase_;
  int k_ = 0;
  bool commanded_ = false;
  // Whether the latest tick-done, and the one before it, dropped this sensor (tick k's sample is
  // a revised one when commanded_ or was_dropped_).
  bool dropped_ = false, was_dropped_ = false;
  int presence_reports_ = 0;
  TickDone done_;  // the tick-done being applied
  SensorReport last_report_;
  std::unique_ptr<estimation::NetworkNode> filter_;
  NetworkView view_;
  ConsensusStep step_;
  int truths_ = 0;  // truth samples taken (realtime: the wait's key)
  int reports_ = 0, measurements_ = 0, skipped_ = 0;
  bool killed_ = false;
  int resumed_at_ = -1;
  int transfer_asks_ = 0;  // state requests sent again (kTransfer)
  long progress_ = 0;
  std::string failure_;
};

}  // namespace ipas::mission
