// The messages and records of an IPAST mission (chapter 5, Appendix C): commands and reports
// between the actor and the sensors, the actor's plans and reconfigurations, membership
// changes, injected faults and restarts. Plain structs. Pure: core only.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "planning/time_expanded.h"

namespace ipas {

enum class SensorState { kIdle, kMoving, kMeasuring, kFailed };

// SensorCommand::target_vertex of a sensor told to stand down: it stays where it is and stops
// measuring until its next command (static IPAS places only the sensors an iteration needs).
inline constexpr int kStandDown = -1;

struct SensorCommand {     // actor -> sensor
  int sensor_id = 0;
  int target_vertex = 0;    // a grid vertex, or kStandDown
  int assigned_basis = -1;  // the basis m_k of (5.5)-(5.8) this sensor serves
  int arrive_tick = 0;      // t_rd in ticks
  int issued_tick = 0;
};

struct SensorReport {      // sensor -> actor
  int sensor_id = 0;
  int tick = 0;
  SensorState state = SensorState::kIdle;
  int vertex = 0;
  int assigned_basis = -1;
  bool has_measurement = false;
  double z = 0.0;
  // The sensor's report sequence number: 0, 1, 2, ... per sensor, one per report. The actor
  // applies each (sensor_id, seq) at most once (ReportLedger), so a report delivered twice (a
  // restarted actor's durable history, a replay) is never applied twice.
  int seq = 0;
  // Which process of this sensor sent it: 0 for the first, K for its K-th restart
  // (faults.sensor_restarts). Once the actor has taken a report of incarnation K, reports of an
  // earlier one are refused.
  int incarnation = 0;
};

struct PlanRecord {
  int index = 0;              // 1-based count of plans
  int l = 0;                  // Appendix C's iteration counter when the plan became available
  int start_tick = 0;         // planning began (line 21)
  int ready_tick = 0;         // t_pd (line 7): the path starts here
  planning::PlannerStatus status = planning::PlannerStatus::kInvalidInput;
  std::vector<int> vertices;  // position per layer of dt_s from ready_tick
  double estimated_cost = 0.0;
  double variance = 0.0;      // (5.20) at ready_tick
  double eps1 = 0.0;          // (5.21)
  bool accepted = false;      // PlanFinal
  Eigen::VectorXd theta_hat;  // the estimate the variance was evaluated with (end of tick - 1)
  // Prop. 2 (5.22) terms for this plan's path over the cycle that produced it (plans >= 2):
  // Var[J | P(t_rd) - P(t_rc)] (reconfiguration), Var[J | P(t_ps) - P(t_rd)] (collection, where
  // the measurements act), Var[J | P(t_pd) - P(t_ps)] (planning). Their sum < 0 means progress.
  bool has_prop2 = false;
  double prop2_reconfig = 0.0, prop2_collect = 0.0, prop2_plan = 0.0;
  int waits = 0;
  long expanded = 0;
  double wall_ms = 0.0;       // real planning time (machine-dependent)
};

struct ReconfigRecord {
  int tick = 0;
  int done_tick = 0;          // t_rd
  std::vector<int> cover;     // K (5.17)
  std::vector<int> bases;     // L (5.18), sorted by threat influence (5.19)
  std::vector<double> influence;
  std::vector<SensorCommand> commands;
};

// A change of who is in the mission (docs/PROTOCOL.md, Membership): a sensor lost (no report within the bound, or
// its process gone) or back (a current report again).
struct MembershipEvent {
  int tick = 0;
  int sensor_id = 0;
  bool alive = false;
  std::string reason;
};

// A fault injected into a mission (scenario faults.inject): sensor `sensor_id` is killed
// (SIGKILL, by its own process in a distributed run) when it reaches tick `tick`, before its
// report; kind "stop" stops it (SIGSTOP) for `seconds` of wall time instead (distributed only:
// not deterministic, the in-process engine does not model it).
// process "actor": the actor is killed at tick `tick` once it has taken the tick's reports and
// before it applies them (sensor_id is -1); a restart (faults.actor_restarts) resumes it from
// its checkpoint of tick - 1 (actor_journal.h). The in-process engine models kill + restart.
struct SensorFault {
  std::string process = "sensor";  // sensor | actor
  int sensor_id = 0;
  int tick = 0;
  std::string kind = "kill";  // kill | stop
  double seconds = 0.0;       // stop only
  bool actor() const { return process == "actor"; }
};

// A restarted actor (the record lists each): killed at `tick`, resumed from its checkpoint of
// `resumed_from` after replaying `replayed_ticks` journaled ticks.
struct ActorRestart {
  int tick = 0;
  int resumed_from = -1;
  int replayed_ticks = 0;
};

// A restarted sensor (faults.sensor_restarts; the record lists each): the actor took the first
// report of its `incarnation`-th restart at `tick`.
struct SensorRestart {
  int sensor_id = 0;
  int tick = 0;
  int incarnation = 0;
};

// A restarted sensor in a network mode (icf | kcf) took the estimates of nodes `from` as of the
// end of step tick-1 as its filter's prior before its report of `tick` (docs/PROTOCOL.md,
// Restarts in the network modes).
struct StateTransfer {
  int sensor_id = 0;
  int tick = 0;
  std::vector<int> from;
};

// The reason recorded when a sensor's report of a tick did not come (in process: it was
// killed; distributed: not within faults.report_timeout).
inline constexpr char kNoReport[] = "no report";

struct ActorStep {
  std::vector<SensorCommand> commands;
  bool done = false;           // arrived at the goal, or failed
};

}  // namespace ipas
