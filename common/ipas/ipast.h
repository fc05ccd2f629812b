// IPAST (chapter 5, Fig. 5.2/5.3, Appendix C) as node-level logic: a field node (truth, clock
// master, referee), sensor nodes and an actor node, each driven tick by tick with plain message
// structs, so the in-process engine here and a distributed engine run the same code. Time is
// counted in integer ticks of dt_kf, so no floating-point drift decides a phase boundary.
// Pure: core only; no DDS.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "estimation/actor_estimator.h"
#include "estimation/kalman.h"
#include "estimation/network.h"
#include "estimation/path_variance.h"
#include "field/dynamics.h"
#include "ipas/ipas.h"
#include "ipas/problem.h"
#include "planning/time_expanded.h"
#include "util/rng.h"

namespace ipas {

struct IpastOptions {
  int n_s = 2;
  double lambda_0 = 1000.0;
  double lambda_1 = 25.0;     // (5.21)
  double t_final = 40.0;      // mission window [0, t_f] (s)
  double dt_kf = 0.05;        // filter step = tick (s)
  double dt_m = 0.1;          // measurement period (s)
  double dt_c = 0.2;          // collection before planning (s)
  double dt_p = 1.0;          // planning duration (s)
  double dt_r = 2.0;          // reconfiguration duration (s)
  double dt_s = 0.25;         // time to traverse one grid edge (s): the vehicle's speed
  bool waiting = false;       // time-expanded planner with waiting (ch. 3) or no-wait (3.4)
  bool nowait_on_graph = true;  // no-wait as Dijkstra on G (Sec. 3.3.1), else optimum on G x T
  double alpha_m = 0.0;       // (3.2) moving cost; (5.1) has none
  double alpha_w = 0.0;       // (3.2) waiting cost beyond the threat
  estimation::KalmanUpdate update = estimation::KalmanUpdate::kTMatrix;
  estimation::VarianceMode variance = estimation::VarianceMode::kPaper;
  InitialPlacement initial = InitialPlacement::kSpread;
  std::uint64_t placement_seed = 0;
  // estimation.{mode, rounds, graph, radius, kcf_gain}: centralized (the actor's filter above,
  // with `update`) or a sensor network with the actor as node n_s (docs/PROTOCOL.md, Consensus over DDS).
  estimation::NetworkOptions network;
};

// Phase durations in ticks; every duration must be a whole number of dt_kf ticks.
struct IpastTicks {
  int m, c, p, r, s, final_tick;
};
// seconds / dt as a whole number of ticks (within 1e-9, relative), or nullopt when it is not one,
// is negative, or is too large for a tick counter. The one test of "a multiple of dt_kf": the
// scenario loader (with its YAML paths) and ToTicks both apply it.
std::optional<long long> WholeTicks(double seconds, double dt);
// Throws std::invalid_argument naming the option when a duration is not a multiple of dt_kf.
IpastTicks ToTicks(const IpastOptions& o);

// ---- messages -----------------------------------------------------------------------------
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
};

// ---- field node: truth, clock master, referee ---------------------------------------------
class FieldNode {
 public:
  FieldNode(const StaticProblem& problem, const field::DiscreteDynamics& dyn, Eigen::VectorXd theta0,
            std::uint64_t seed);
  int tick() const { return tick_; }
  // c(x_v, t_k) at the current tick; what a sensor at v measures before its own noise.
  double TrueThreat(int vertex) const;
  // Theta_{k+1} = A Theta_k + w_k, w_k ~ N(0, Q) from the field's own stream (3.6).
  void Advance();
  void AdvanceTo(int tick);
  const std::vector<Eigen::VectorXd>& history() const { return history_; }
  // Ticks at which c <= 0 somewhere on the grid (the model's positivity assumption broke).
  const std::vector<int>& nonpositive_ticks() const { return nonpositive_ticks_; }

 private:
  const StaticProblem& problem_;
  Eigen::MatrixXd a_;
  Eigen::MatrixXd q_chol_;
  util::Rng rng_;
  int tick_ = 0;
  std::vector<Eigen::VectorXd> history_;  // Theta_k for k = 0..tick_
  std::vector<int> nonpositive_ticks_;
};

// ---- sensor node --------------------------------------------------------------------------
class SensorNode {
 public:
  SensorNode(int id, int vertex, int assigned_basis, double noise_std, int m_ticks,
             std::uint64_t seed);
  int id() const { return id_; }
  int vertex() const { return vertex_; }
  void OnCommand(const SensorCommand& c);
  // Whether it measures at this tick (on station, not stood down, and on the dt_m grid).
  bool Measures(int tick) const;
  // The report of this tick; `true_threat` is the field's c at vertex() when Measures(tick).
  SensorReport Report(int tick, double true_threat);

 private:
  int id_, vertex_, assigned_;
  double noise_std_;
  int m_ticks_;
  int arrive_tick_ = 0;
  bool stood_down_ = false;
  int reports_ = 0;  // the next report's seq
  util::Rng rng_;
};

// ---- actor node ---------------------------------------------------------------------------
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

// The reason recorded when a sensor's report of a tick did not come (in process: it was
// killed; distributed: not within faults.report_timeout).
inline constexpr char kNoReport[] = "no report";

struct ActorStep {
  std::vector<SensorCommand> commands;
  bool done = false;           // arrived at the goal, or failed
};

// ---- decentralized estimation (network modes) ----------------------------------------------
// Network node ids: sensor k is node k, the actor is node n_s. In a network mode a tick's
// filter step follows the actor's Tick (which Predict()s the actor's node, Appendix C line 30):
// every sensor's NetworkNode Predict()s, the topology is built from NetworkPositions, every node
// BeginStep()s with its NetworkMeasurement (the actor's has no rows), the rounds run, every node
// FinishStep()s (estimation/network.h).

// Sensor k's own measurement of this tick: its report's row Phi(x_v)^T and y = z - B when the
// report carries a measurement and no command of this tick addresses sensor k (a sensor told to
// reconfigure at t discards its t measurement, as the centralized actor does, Appendix C line
// 31: t < t_rd); otherwise no rows.
estimation::LocalMeasurement NetworkMeasurement(const StaticProblem& problem,
                                                const SensorReport& report,
                                                const std::vector<SensorCommand>& commands);
// Node positions (workspace units) for the disk graph: the sensors' current vertices (a
// commanded sensor is counted at its target), then the actor's current vertex.
std::vector<Eigen::Vector2d> NetworkPositions(const StaticProblem& problem,
                                              const std::vector<int>& sensor_vertices,
                                              int actor_vertex);

class ActorNode {
 public:
  ActorNode(const StaticProblem& problem, const field::DiscreteDynamics& dyn,
            const IpastOptions& options, std::vector<int> initial_sensors,
            std::vector<int> initial_bases);

  // One tick of Appendix C (lines 7-34) with this tick's reports (any order: sorted by id
  // here). Reports with a bad id, tick or vertex are dropped and counted.
  // In a network mode the reports only update the actor's book-keeping: its estimate is its
  // network node's, which the engine's network step updates after Tick; throws
  // std::logic_error if the engine did not run the previous ticks' network steps.
  ActorStep Tick(int tick, std::vector<SensorReport> reports);

  // Membership (docs/PROTOCOL.md, Membership), from the actor role before Tick(tick): a lost sensor gets no more
  // commands and its basis goes to a live sensor at the next reconfiguration; its reports are
  // dropped until SensorBack. Each change is recorded once.
  void SensorLost(int id, int tick, const std::string& reason);
  void SensorBack(int id, int tick, const std::string& reason);
  bool sensor_alive(int id) const { return alive_.at(id); }
  // Where the actor has sent sensor id (its reports of the next tick come from there).
  int sensor_vertex(int id) const { return sensor_vertex_.at(id); }
  const std::vector<MembershipEvent>& membership() const { return membership_; }

  // Diagnostics.
  const std::vector<PlanRecord>& plans() const { return plans_; }
  const std::vector<ReconfigRecord>& reconfigs() const { return reconfigs_; }
  const estimation::ActorEstimator& filter() const { return est_; }
  // The engine drives the actor's network node through this (network modes).
  estimation::ActorEstimator& estimator() { return est_; }
  bool plan_final() const { return plan_final_; }
  bool plan_fail() const { return plan_fail_; }
  int l() const { return l_; }
  int position() const { return position_; }
  int arrival_tick() const { return arrival_tick_; }
  int measurements_applied() const { return measurements_applied_; }
  int dropped_reports() const { return dropped_reports_; }
  // Var and eps1 of the latest plan's path with the covariance at the end of the last tick.
  double CurrentVariance() const;
  double CurrentEps1() const;
  double PathVariance(const std::vector<int>& path) const;
  double PathEps1(const std::vector<int>& path) const;
  const IpastTicks& ticks() const { return ticks_; }

 private:
  PlanRecord Plan(int tick, int ready_tick);
  ReconfigRecord Reconfigure(int tick, const std::vector<int>& path);

  const StaticProblem& problem_;
  IpastOptions options_;
  IpastTicks ticks_;
  estimation::ActorEstimator est_;
  Eigen::MatrixXd p_grid_np_;  // P_grid / N_P (5.21)
  std::vector<int> sensor_vertex_, sensor_basis_;
  // Appendix C state.
  bool sr_flag_ = false, plan_flag_ = true, plan_final_ = false, plan_fail_ = false;
  bool plan_available_ = false, plan_update_new_ = false, incremented_iter_ = false;
  int l_ = 1, k_pd_ = 0, k_rd_ = 0;
  std::optional<PlanRecord> pending_;
  std::vector<PlanRecord> plans_;
  std::vector<ReconfigRecord> reconfigs_;
  int exec_start_ = -1, position_ = 0, arrival_tick_ = -1;
  int measurements_applied_ = 0, dropped_reports_ = 0;
  std::vector<bool> alive_;
  std::vector<MembershipEvent> membership_;
  // Covariances entering the ticks of the last reconfiguration (rc), its completion (rd) and the
  // last planning start (ps), for the Prop. 2 terms.
  Eigen::MatrixXd p_rc_, p_rd_, p_ps_;
};

// ---- in-process engine --------------------------------------------------------------------
struct IpastTimelinePoint {
  int tick = 0;
  double var_current = 0.0, eps1_current = 0.0;  // the latest plan's path (0 before the first)
  double var_watch = 0.0, eps1_watch = 0.0;      // the watched path (e.g. the final one)
};

// Per tick, the referee's view of the actor's estimate after the tick's update: the truth is
// the field's Theta_k, which the actor never sees. messages/bytes: consensus messages published
// in this tick's network step by all nodes (0 in centralized and local mode).
struct EstimationPoint {
  int tick = 0;
  double rmse = 0.0;  // sqrt(mean_n (theta_hat_n - Theta_n)^2)
  double nees = 0.0;  // (theta_hat - Theta)^T P^-1 (theta_hat - Theta)
  long messages = 0;
  long bytes = 0;
  int isolated = 0;   // network nodes without a link in this tick's graph
};

struct IpastMissionResult {
  std::string outcome;         // "arrived", "plan_fail", "not_converged"
  std::vector<PlanRecord> plans;
  std::vector<ReconfigRecord> reconfigs;
  std::vector<IpastTimelinePoint> timeline;
  std::vector<int> initial_sensors, initial_bases;  // s_0 and the bases they serve
  int final_tick = 0;
  int arrival_tick = -1;
  int measurements_applied = 0;
  std::vector<MembershipEvent> membership;
  std::vector<SensorFault> faults;  // what was injected (the record lists it)
  std::vector<ActorRestart> actor_restarts;
  int dropped_reports = 0;
  // Referee (truth): incurred cost of the executed path, true optima from t = 0 with and
  // without waiting, and per plan the true cost of its path and the optimum from its start.
  double incurred_cost = 0.0;
  double true_optimal_wait_from_0 = 0.0;
  double true_optimal_nowait_from_0 = 0.0;
  std::vector<double> plan_true_cost;
  std::vector<double> plan_true_optimum;
  std::vector<int> nonpositive_ticks;
  Eigen::MatrixXd p_inf;             // steady state with no measurements (Remark 4)
  double final_var_p_inf = 0.0;      // Var[J(last path found) | P_inf] (Fig. 6.27)
  // Estimation quality and network load (in-process engine), per tick and per node.
  std::vector<EstimationPoint> estimation;
  std::vector<long> node_messages, node_bytes;  // network node ids: sensors, then the actor
};

struct IpastSetup {
  const StaticProblem* problem = nullptr;
  field::DiscreteDynamics dynamics;
  Eigen::VectorXd theta0;
  std::uint64_t seed = 1;
  std::vector<SensorFault> faults;  // injected; the in-process engine models kind "kill"
};

// The actor's half of a mission result (plans, reconfigurations, counters, outcome); every
// engine fills it the same way.
void CollectActorOutcome(const ActorNode& actor, int final_tick, IpastMissionResult* res);

// s_0 of IPAST: N_S sensors (InitialSensors, padded to N_S) and the basis each one identifies.
void InitialIpastPlacement(const StaticProblem& problem, const IpastOptions& options,
                           std::vector<int>* sensors, std::vector<int>* bases);

// The referee, shared by every engine: advances the truth to t_f and fills res's scores
// (incurred cost, true optima, per-plan true costs, P_inf) from res.plans.
void ScoreIpastMission(const IpastSetup& setup, const IpastOptions& options, FieldNode& field,
                       IpastMissionResult& res);

// What an observer sees at the end of each tick (tests, studies): read-only.
struct IpastTickView {
  int tick = 0;
  const ActorNode* actor = nullptr;
  const Eigen::VectorXd* truth = nullptr;  // Theta_k, the field's state at this tick
  // Network modes only (else empty / null): the sensors' filters, this tick's topology and the
  // measurements the nodes began the step with (node id order).
  const std::vector<const estimation::NetworkNode*>* sensor_filters = nullptr;
  const estimation::NetworkTopology* topology = nullptr;
  const std::vector<estimation::LocalMeasurement>* measurements = nullptr;
};
using IpastObserver = std::function<void(const IpastTickView&)>;

// True threat layers c(x_v, t_k0 + j dt_s) from a truth history, floored at 1e-3 like every
// cost that enters a planner (referee and tests).
Eigen::MatrixXd ThreatLayers(const StaticProblem& problem, const std::vector<Eigen::VectorXd>& theta,
                             int k0, int s_ticks, int n_layers);

}  // namespace ipas
