// The ports of a mission's roles: how a role's schedule (actor_role.h, sensor_role.h,
// field_role.h) meets the world. A role never blocks and never sees a transport: it takes what
// its input ports hold now, sends through its output ports, and when it cannot go on it returns
// a Wait that says which input it needs, for how long at most, and whose death ends the wait.
// An engine plugs ports in and drives roles:
//   - the in-process engine (inproc_engine.h): in-memory queues, every role advanced in turn;
//   - the DDS processes (actor/, sensor_agent/, field_sim/): Fast DDS readers and writers, one
//     role per process, waiting (bounded, with liveliness) while the role waits.
// Everything about the mission is decided by the role; the ports only move samples.
// Pure: core only; no DDS.
#pragma once

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "estimation/network.h"
#include "ipas/actor_journal.h"
#include "ipas/ipast.h"
#include "ipas/validate.h"
#include "mission/sensor_checkpoint.h"

namespace ipas::mission {

// ---- samples between roles ------------------------------------------------------------------

// actor -> field simulator and sensors, once per tick: the tick is done; the commands it issued.
struct TickDone {
  int tick = 0;
  std::vector<SensorCommand> commands;  // sorted by sensor id, at most one per sensor
  bool done = false;
  int n_plans = 0;                      // plans published so far
  int actor_vertex = -1;                // where the actor is (-1: static IPAS)
  // Sensors the mission has dropped (sorted): the field simulator writes them no truth sample
  // from the next one on; a dropped sensor that is alive sends, for each tick, a report without
  // a measurement (its presence) instead of waiting for a sample, until it is taken back.
  std::vector<int> dropped;
};

// field simulator -> sensor k, once per tick (and again, revised, when the tick's tick-done
// commanded sensor k): what a sensor at `vertex` measures at `tick` before its own noise.
struct TruthSample : TruthSampleView {
  bool revised = false;
};

// field simulator -> everyone: the clock (realtime) and the end of the mission (stop).
struct ClockTick {
  int tick = 0;
  double time_s = 0.0;
  bool stop = false;
};

// A consensus message between network nodes: a round's message, or the state transfer to a
// rejoining node (docs/PROTOCOL.md, Restarts in the network modes): a request for the estimate
// as of the end of step `step`, and its reply; or, after the mission's last step `step`, a
// node's word that it has finished that step, so has every message of it from its neighbours
// (kFinished: they leave only once they have it; docs/PROTOCOL.md, Consensus over DDS).
// `message` (a round) or `estimate` (a reply) is empty when the sample could not be read as one
// of this mission's (wrong sizes, non-finite numbers): it is dropped and counted.
enum class ConsensusKind { kRound, kStateRequest, kStateReply, kFinished };
struct ConsensusEnvelope {
  int from = 0, to = 0, step = 0, round = 0;
  std::optional<estimation::NetworkMessage> message;
  ConsensusKind kind = ConsensusKind::kRound;
  std::optional<estimation::NodeEstimate> estimate;
};

// A sample with the writer it came from (the actor tells sensors' report writers apart).
template <class T>
struct FromWriter {
  T sample;
  long writer = 0;
};

// The actor's live status, for monitors and the launcher's progress line.
enum class MissionState { kRunning, kArrived, kPlanFail, kNotConverged };
struct StatusUpdate {
  int tick = 0;
  MissionState state = MissionState::kRunning;
  int plans = 0;
  int l = 0;
  int actor_vertex = -1;  // where the actor is (-1: static IPAS)
  std::string reason;
};

// ---- waiting ----------------------------------------------------------------------------------

enum class Input { kNone, kReports, kTickDone, kTruth, kConsensus, kPlans, kClock, kWallTime, kAny };
enum class Peer { kNone, kActor, kField };

// What a role needs before it can go on (kNone: nothing, it only yields its turn). Waits with the same (input, key) are one wait: its
// bound runs from the first time it was returned.
struct Wait {
  Input input = Input::kNone;
  long key = 0;
  double bound_s = 0.0;        // then WaitEnded(kExpired)
  Peer peer = Peer::kNone;     // its death (liveliness lapsed for grace_s) ends the wait
  double grace_s = 3.0;
  bool peer_needs_empty = true;  // gone only once the input holds nothing more
  Peer peer2 = Peer::kNone;    // a second peer watched the same way (realtime sensors)
  int tick = 0;                // kWallTime: wait until this tick's wall time (realtime)
  bool peer_any_pass = false;  // a gone peer ends the wait even while samples still come
};

enum class WaitEnd { kExpired, kPeerGone, kShutdown };

// Why a wait for `what` (from `peer`) ended without it, as the sentence a failure says.
inline std::string WaitEndedReason(WaitEnd why, const std::string& what, const std::string& peer,
                                   double bound_s) {
  switch (why) {
    case WaitEnd::kPeerGone:
      return peer + " is gone (its liveliness lapsed) while waiting for " + what;
    case WaitEnd::kShutdown:
      return "stopped by a signal while waiting for " + what;
    case WaitEnd::kExpired:
      break;
  }
  char b[32];
  std::snprintf(b, sizeof b, "%g", bound_s);
  return what + " did not come within " + b + " s";
}

struct Progress {
  bool finished = false;
  Wait wait;  // when not finished
  static Progress Done() { return {true, {}}; }
  static Progress Waiting(const Wait& w) { return {false, w}; }
};

// Lines for the process's log (spdlog in a process; dropped or kept in process).
class LogPort {
 public:
  virtual ~LogPort() = default;
  virtual void Info(const std::string& line) = 0;
  virtual void Warn(const std::string& line) = 0;
};

// An injected fault strikes the process that runs the role: a process kills (SIGKILL) or stops
// (SIGSTOP, `seconds`) itself; the in-process engine models a kill.
class FaultPort {
 public:
  virtual ~FaultPort() = default;
  virtual void Strike(const SensorFault& f) = 0;
};

// One network node's consensus traffic (estimation modes icf | kcf | local).
class ConsensusPort {
 public:
  virtual ~ConsensusPort() = default;
  // Sends m to node `to`; false when it cannot be written.
  virtual bool Send(int to, const ConsensusEnvelope& m) = 0;
  virtual std::optional<ConsensusEnvelope> Take() = 0;
};

// ---- each role's ports ------------------------------------------------------------------------

class SensorPorts : public LogPort, public FaultPort {
 public:
  virtual std::optional<TickDone> TakeTickDone() = 0;
  virtual std::optional<TruthSample> TakeTruth() = 0;
  virtual std::optional<ClockTick> TakeClock() = 0;       // realtime
  virtual bool PublishReport(const SensorReport& r) = 0;  // false: cannot write
  virtual ConsensusPort* Consensus() = 0;                 // null: centralized
  // Null unless the sensor may be restarted (faults.sensor_restarts).
  virtual SensorCheckpointPort* Checkpoint() { return nullptr; }
};

class FieldPorts : public LogPort {
 public:
  virtual std::optional<TickDone> TakeTickDone() = 0;
  virtual std::optional<PlanRecord> TakePlan() = 0;
  virtual bool PublishTruth(const TruthSample& t) = 0;
  virtual bool PublishClock(const ClockTick& c) = 0;
  // Realtime: whether the actor's liveliness has lapsed (checked every tick).
  virtual bool ActorGone() = 0;
  // Wall-clock marks for the process's own timing (the lockstep tick, the ticks' wall time).
  virtual void TickBegan(int) {}
  virtual void TickTaken(int) {}
  virtual void TicksOver(int) {}
};

// The actor's checkpoint store (actor_journal.h): files in a process, memory in process.
class JournalPort {
 public:
  virtual ~JournalPort() = default;
  virtual void Create(const JournalHeader& h) = 0;
  // The journal and the state written so far (state.tick -1: none); throws on a bad journal.
  virtual JournalContents Read(const JournalHeader& h, ActorCheckpoint* state) = 0;
  virtual void Reopen() = 0;  // append after Read
  virtual void AppendTick(const JournalTick& t) = 0;
  virtual void AppendFault(const JournalFault& f) = 0;
  virtual void WriteState(const ActorCheckpoint& c) = 0;
};

class ActorPorts : public LogPort, public FaultPort {
 public:
  virtual std::optional<FromWriter<SensorReport>> TakeReport() = 0;
  virtual std::optional<ClockTick> TakeClock() = 0;  // realtime
  // Whether the writer `writer` (of a report the actor accepted) has lost its liveliness.
  virtual bool WriterLapsed(long writer) = 0;
  virtual bool PublishPlan(const PlanRecord& p) = 0;
  virtual bool PublishTickDone(const TickDone& d) = 0;
  virtual void PublishStatus(const StatusUpdate&) {}
  virtual ConsensusPort* Consensus() = 0;  // null: centralized
  virtual JournalPort* Journal() = 0;      // null: no checkpoints
  // A resumed actor meets its peers again: the field simulator (bounded; returns whether it is
  // there) and, bounded, `live_sensors` report writers.
  virtual bool Rejoin(int live_sensors, bool mission_over) = 0;
};

}  // namespace ipas::mission
