#include "ipas/ipast.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <limits>
#include <memory>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "estimation/consistency.h"
#include "ipas/actor_journal.h"
#include "planning/no_wait_graph.h"
#include "util/check.h"

namespace ipas {

namespace {

int ToTick(double seconds, double dt, const char* name) {
  const std::optional<long long> r = WholeTicks(seconds, dt);
  if (!r || *r > std::numeric_limits<int>::max())
    throw std::invalid_argument(std::string(name) + " must be a non-negative multiple of dt_kf");
  return static_cast<int>(*r);
}

planning::TimeExpandedProblem PlanningProblem(const StaticProblem& pb, const Eigen::MatrixXd& threat,
                                              const IpastOptions& o) {
  planning::TimeExpandedProblem tp;
  tp.grid = &pb.grid;
  tp.threat = &threat;
  tp.start = pb.start;
  tp.goal = pb.goal;
  tp.alpha_m = o.alpha_m;
  tp.wait.kind = planning::WaitCost::Kind::kConstant;
  tp.wait.alpha_w = o.alpha_w;
  tp.allow_wait = o.waiting;
  return tp;
}

// Waiting: exact A* on G x T (ch. 3). No-wait: Dijkstra on G with time-dependent costs
// (Sec. 3.3.1, as chapter 5 plans), or the exact no-wait optimum on G x T.
planning::TimedPath PlanFor(const planning::TimeExpandedProblem& tp, const IpastOptions& o) {
  if (!o.waiting && o.nowait_on_graph) return planning::PlanNoWaitOnGraph(tp);
  return planning::PlanTimeExpanded(tp, planning::TimedPlanner::kAStar);
}

int LayersInWindow(int from_tick, const IpastTicks& t) {
  return from_tick > t.final_tick ? 0 : (t.final_tick - from_tick) / t.s + 1;
}

}  // namespace

std::optional<long long> WholeTicks(double seconds, double dt) {
  const double k = seconds / dt;
  if (!(k >= 0.0 && k < 1e18)) return std::nullopt;  // also NaN; llround is exact below 2^63
  const long long r = std::llround(k);
  if (std::abs(k - static_cast<double>(r)) > 1e-9 * std::max(1.0, k)) return std::nullopt;
  return r;
}

IpastTicks ToTicks(const IpastOptions& o) {
  if (!(o.dt_kf > 0.0)) throw std::invalid_argument("dt_kf must be > 0");
  IpastTicks t;
  t.m = ToTick(o.dt_m, o.dt_kf, "dt_m");
  t.c = ToTick(o.dt_c, o.dt_kf, "dt_c");
  t.p = ToTick(o.dt_p, o.dt_kf, "dt_p");
  t.r = ToTick(o.dt_r, o.dt_kf, "dt_r");
  t.s = ToTick(o.dt_s, o.dt_kf, "dt_s");
  t.final_tick = ToTick(o.t_final, o.dt_kf, "t_final");
  if (t.m < 1) throw std::invalid_argument("dt_m must be at least dt_kf");
  if (t.s < 1) throw std::invalid_argument("dt_s must be at least dt_kf");
  return t;
}

Eigen::MatrixXd ThreatLayers(const StaticProblem& problem,
                             const std::vector<Eigen::VectorXd>& theta, int k0, int s_ticks,
                             int n_layers) {
  Eigen::MatrixXd m(n_layers, problem.grid.size());
  for (int j = 0; j < n_layers; ++j)
    m.row(j) = planning::FlooredCosts(problem.FieldOnGrid(theta[k0 + j * s_ticks])).transpose();
  return m;
}

// ---- field ---------------------------------------------------------------------------------

FieldNode::FieldNode(const StaticProblem& problem, const field::DiscreteDynamics& dyn,
                     Eigen::VectorXd theta0, std::uint64_t seed)
    : problem_(problem), a_(dyn.a), rng_(util::MixSeed({seed, 0xF1E1D})) {
  Eigen::LLT<Eigen::MatrixXd> llt(dyn.q);
  IPAS_DEMAND(llt.info() == Eigen::Success);
  q_chol_ = llt.matrixL();
  history_.push_back(std::move(theta0));
  if (problem_.FieldOnGrid(history_.back()).minCoeff() <= 0.0) nonpositive_ticks_.push_back(0);
}

double FieldNode::TrueThreat(int vertex) const {
  return problem_.offset + problem_.h.row(vertex).dot(history_.back());
}

void FieldNode::Advance() {
  Eigen::VectorXd w(a_.rows());
  for (Eigen::Index i = 0; i < w.size(); ++i) w[i] = rng_.Normal();
  history_.push_back(a_ * history_.back() + q_chol_ * w);
  ++tick_;
  if (problem_.FieldOnGrid(history_.back()).minCoeff() <= 0.0) nonpositive_ticks_.push_back(tick_);
}

void FieldNode::AdvanceTo(int tick) {
  while (tick_ < tick) Advance();
}

// ---- sensor --------------------------------------------------------------------------------

SensorNode::SensorNode(int id, int vertex, int assigned_basis, double noise_std, int m_ticks,
                       std::uint64_t seed)
    : id_(id),
      vertex_(vertex),
      assigned_(assigned_basis),
      noise_std_(noise_std),
      m_ticks_(m_ticks),
      rng_(util::MixSeed({seed, 0x5E25, static_cast<std::uint64_t>(id)})) {}

void SensorNode::OnCommand(const SensorCommand& c) {
  stood_down_ = c.target_vertex == kStandDown;
  if (!stood_down_) vertex_ = c.target_vertex;
  assigned_ = stood_down_ ? -1 : c.assigned_basis;
  arrive_tick_ = c.arrive_tick;
}

bool SensorNode::Measures(int tick) const {
  return !stood_down_ && tick >= arrive_tick_ && tick % m_ticks_ == 0;
}

SensorReport SensorNode::Report(int tick, double true_threat) {
  SensorReport r;
  r.sensor_id = id_;
  r.seq = reports_++;
  r.tick = tick;
  r.vertex = vertex_;
  r.assigned_basis = assigned_;
  if (stood_down_) {
    r.state = SensorState::kIdle;
  } else if (tick < arrive_tick_) {
    r.state = SensorState::kMoving;
  } else if (Measures(tick)) {
    r.state = SensorState::kMeasuring;
    r.has_measurement = true;
    r.z = true_threat + noise_std_ * rng_.Normal();
  } else {
    r.state = SensorState::kIdle;
  }
  return r;
}

// ---- actor ---------------------------------------------------------------------------------

ActorNode::ActorNode(const StaticProblem& problem, const field::DiscreteDynamics& dyn,
                     const IpastOptions& options, std::vector<int> initial_sensors,
                     std::vector<int> initial_bases)
    : problem_(problem),
      options_(options),
      ticks_(ToTicks(options)),
      est_(dyn.a, dyn.q, options.lambda_0, options.update, options.network, options.n_s),
      sensor_vertex_(std::move(initial_sensors)),
      sensor_basis_(std::move(initial_bases)),
      alive_(options.n_s, true) {
  p_grid_np_ = problem.p_grid / static_cast<double>(problem.basis.size());
  position_ = problem.start;
}

double ActorNode::PathVariance(const std::vector<int>& path) const {
  return estimation::PathQuadratic(problem_.h, path, est_.covariance(), options_.variance);
}

double ActorNode::PathEps1(const std::vector<int>& path) const {
  // (5.21) eps1 = lambda_1^2 sum Phi^T (P_grid / N_P) Phi
  return options_.lambda_1 * options_.lambda_1 *
         estimation::PathQuadratic(problem_.h, path, p_grid_np_, options_.variance);
}

double ActorNode::CurrentVariance() const {
  return plans_.empty() ? 0.0 : PathVariance(plans_.back().vertices);
}
double ActorNode::CurrentEps1() const {
  return plans_.empty() ? 0.0 : PathEps1(plans_.back().vertices);
}

PlanRecord ActorNode::Plan(int tick, int ready_tick) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  PlanRecord rec;
  rec.start_tick = tick;
  rec.ready_tick = ready_tick;
  p_ps_ = est_.covariance();
  const int layers = LayersInWindow(ready_tick, ticks_);
  if (layers < 2) {
    rec.status = planning::PlannerStatus::kNoPathInWindow;
    return rec;
  }
  // The predicted field Theta_hat(t) = A^n Theta_hat over the window [t_pd, t_f] (Appendix C line 25; docs/ALGORITHMS.md, IPAST);
  // the estimate entering this tick is at t_{k-1}.
  const Eigen::MatrixXd& a = est_.a();
  Eigen::VectorXd th = est_.theta();
  int at = tick - 1;
  Eigen::MatrixXd threat(layers, problem_.grid.size());
  for (int j = 0; j < layers; ++j) {
    const int k = ready_tick + j * ticks_.s;
    for (; at < k; ++at) th = a * th;
    threat.row(j) = planning::FlooredCosts(problem_.FieldOnGrid(th)).transpose();
  }
  const planning::TimeExpandedProblem tp = PlanningProblem(problem_, threat, options_);
  const planning::TimedPath path = PlanFor(tp, options_);
  rec.status = path.status;
  rec.vertices = path.vertices;
  rec.estimated_cost = path.cost;
  rec.waits = path.waits;
  rec.expanded = path.expanded;
  rec.wall_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  return rec;
}

void ActorNode::SensorLost(int id, int tick, const std::string& reason) {
  if (id < 0 || id >= options_.n_s || !alive_[id]) return;
  alive_[id] = false;
  membership_.push_back({tick, id, false, reason});
}

void ActorNode::SensorBack(int id, int tick, const std::string& reason) {
  if (id < 0 || id >= options_.n_s || alive_[id]) return;
  alive_[id] = true;
  membership_.push_back({tick, id, true, reason});
}

ReconfigRecord ActorNode::Reconfigure(int tick, const std::vector<int>& path) {
  ReconfigRecord rec;
  rec.tick = tick;
  p_rc_ = est_.covariance();
  rec.done_tick = tick + ticks_.r;  // Fig. 5.3 line 5: t_rd = t_k + dt_r
  rec.cover = MinimalCover(problem_, path);  // (5.17)
  // (5.19) threat influence Var[J]_phi_n = sum_i Var[theta_n] phi_n(x_vi)^2, sorted descending.
  const Eigen::MatrixXd& p = est_.covariance();
  std::vector<std::pair<double, int>> keyed;
  for (int n : rec.cover) {
    double s = 0.0;
    for (int v : path) s += problem_.h(v, n) * problem_.h(v, n);
    keyed.emplace_back(p(n, n) * s, n);
  }
  std::stable_sort(keyed.begin(), keyed.end(),
                   [](const auto& x, const auto& y) { return x.first > y.first; });
  // (5.18) with the live sensors only: a lost sensor's basis goes to a live one.
  std::vector<int> live;
  for (int k = 0; k < options_.n_s; ++k)
    if (alive_[k]) live.push_back(k);
  const int nl = std::min<int>(static_cast<int>(live.size()), static_cast<int>(keyed.size()));
  for (int i = 0; i < nl; ++i) {
    rec.bases.push_back(keyed[i].second);
    rec.influence.push_back(keyed[i].first);
  }
  // The i-th live sensor serves L[i]; the others hold their station. Every sensor waits for
  // t_rd. A lost sensor gets no command.
  int slot = 0;
  for (int k = 0; k < options_.n_s; ++k) {
    if (!alive_[k]) continue;
    SensorCommand c;
    c.sensor_id = k;
    c.issued_tick = tick;
    c.arrive_tick = rec.done_tick;
    if (slot < nl) {
      c.assigned_basis = rec.bases[slot];
      c.target_vertex = problem_.grid.Nearest(problem_.basis.centre(rec.bases[slot]));
      ++slot;
    } else {
      c.assigned_basis = sensor_basis_[k];
      c.target_vertex = sensor_vertex_[k];
    }
    sensor_vertex_[k] = c.target_vertex;
    sensor_basis_[k] = c.assigned_basis;
    rec.commands.push_back(c);
  }
  return rec;
}

ActorStep ActorNode::Tick(int tick, std::vector<SensorReport> reports) {
  ActorStep out;
  // A network mode needs an engine that runs the network step after every tick; without one the
  // actor would plan on an estimate that never sees a measurement.
  if (!est_.centralized() && est_.node().steps() != tick)
    throw std::logic_error(std::string("estimation.mode ") + estimation::ModeName(est_.mode()) +
                           ": the engine ran " + std::to_string(est_.node().steps()) +
                           " network steps before tick " + std::to_string(tick) +
                           " (this engine does not carry the consensus filters)");
  if (!reconfigs_.empty() && tick == k_rd_) p_rd_ = est_.covariance();
  // Lines 7-17: the plan started at line 21 becomes available at t_pd.
  if (tick >= k_pd_ && plan_update_new_) {
    IPAS_DEMAND(pending_.has_value());
    PlanRecord plan = std::move(*pending_);
    pending_.reset();
    plan_available_ = true;
    plan_update_new_ = false;
    plan.index = static_cast<int>(plans_.size()) + 1;
    plan.l = l_;
    if (plan.status != planning::PlannerStatus::kExactSolution) {
      plan_fail_ = true;  // line 17: return failure
      plans_.push_back(std::move(plan));
      out.done = true;
      return out;
    }
    plan.theta_hat = est_.theta();
    plan.variance = PathVariance(plan.vertices);  // (5.20)
    if (!reconfigs_.empty() && p_rd_.size() && p_ps_.size()) {
      auto var = [&](const Eigen::MatrixXd& m) {
        return estimation::PathQuadratic(problem_.h, plan.vertices, m, options_.variance);
      };
      plan.has_prop2 = true;
      plan.prop2_reconfig = var(p_rd_ - p_rc_);
      plan.prop2_collect = var(p_ps_ - p_rd_);
      plan.prop2_plan = var(est_.covariance() - p_ps_);
    }
    plan.eps1 = PathEps1(plan.vertices);          // (5.21)
    if (plan.variance > plan.eps1) {
      sr_flag_ = true;
    } else {
      plan_final_ = true;
      plan.accepted = true;
      exec_start_ = tick;
    }
    plans_.push_back(std::move(plan));
  }
  // Lines 18-20.
  if (plan_available_ && tick >= k_rd_ && !incremented_iter_) {
    ++l_;
    incremented_iter_ = true;
  }
  // Lines 21-25: start planning after dt_c of measurements on station.
  if (plan_flag_ && !plan_fail_ && tick >= k_rd_ + ticks_.c) {
    plan_flag_ = false;
    k_pd_ = tick + ticks_.p;
    plan_update_new_ = true;
    pending_ = Plan(tick, k_pd_);
  }
  // Lines 26-29: sensor reconfiguration once the plan is in.
  if (sr_flag_ && !plan_fail_ && tick >= k_pd_) {
    sr_flag_ = false;
    incremented_iter_ = false;
    ReconfigRecord rc = Reconfigure(tick, plans_.back().vertices);
    k_rd_ = rc.done_tick;
    plan_flag_ = true;  // Fig. 5.3 line 6
    out.commands = rc.commands;
    reconfigs_.push_back(std::move(rc));
  }
  // Line 30: predict; line 31-32: measurement update from the sensors on station.
  est_.Predict();
  if (tick >= k_rd_ && tick % ticks_.m == 0) {
    std::sort(reports.begin(), reports.end(),
              [](const SensorReport& x, const SensorReport& y) { return x.sensor_id < y.sensor_id; });
    std::vector<int> rows, assigned;
    std::vector<double> ys;
    int last_id = -1;
    for (const SensorReport& r : reports) {
      const bool ok = r.sensor_id >= 0 && r.sensor_id < options_.n_s && r.sensor_id != last_id &&
                      alive_[r.sensor_id] && r.tick == tick && r.vertex >= 0 &&
                      r.vertex < problem_.grid.size() && std::isfinite(r.z) &&
                      r.vertex == sensor_vertex_[r.sensor_id];
      if (!ok) {
        ++dropped_reports_;
        continue;
      }
      last_id = r.sensor_id;
      if (!r.has_measurement) continue;
      rows.push_back(r.vertex);
      assigned.push_back(sensor_basis_[r.sensor_id]);
      ys.push_back(r.z - problem_.offset);
    }
    if (!rows.empty()) {
      Eigen::MatrixXd h(rows.size(), problem_.basis.size());
      Eigen::VectorXd y(rows.size());
      for (std::size_t i = 0; i < rows.size(); ++i) {
        h.row(i) = problem_.h.row(rows[i]);
        y[i] = ys[i];
      }
      // In a network mode the same measurements enter the sensors' own filters instead.
      if (est_.centralized()) est_.Update(h, y, problem_.noise_std, assigned);
      measurements_applied_ += static_cast<int>(rows.size());
    }
  }
  // Lines 33-34: execute the accepted path, one grid edge per dt_s.
  if (plan_final_) {
    const PlanRecord& fin = plans_.back();
    const int elapsed = tick - exec_start_;
    if (elapsed % ticks_.s == 0) {
      const int layer = std::min<int>(elapsed / ticks_.s, static_cast<int>(fin.vertices.size()) - 1);
      position_ = fin.vertices[layer];
      if (layer == static_cast<int>(fin.vertices.size()) - 1) {
        arrival_tick_ = tick;
        out.done = true;
      }
    }
  }
  return out;
}

// ---- engine --------------------------------------------------------------------------------

void ScoreIpastMission(const IpastSetup& setup, const IpastOptions& options, FieldNode& field,
                       IpastMissionResult& res) {
  const StaticProblem& pb = *setup.problem;
  const IpastTicks ticks = ToTicks(options);
  // The realised truth through t_f scores every plan.
  field.AdvanceTo(ticks.final_tick);
  res.nonpositive_ticks = field.nonpositive_ticks();
  const auto& hist = field.history();
  auto optimum = [&](int from_tick, bool wait) {
    const int layers = LayersInWindow(from_tick, ticks);
    if (layers < 2) return std::numeric_limits<double>::quiet_NaN();
    const Eigen::MatrixXd threat = ThreatLayers(pb, hist, from_tick, ticks.s, layers);
    IpastOptions o = options;
    o.waiting = wait;
    const planning::TimedPath tpath = PlanFor(PlanningProblem(pb, threat, o), o);
    return tpath.status == planning::PlannerStatus::kExactSolution
               ? tpath.cost
               : std::numeric_limits<double>::quiet_NaN();
  };
  res.true_optimal_wait_from_0 = optimum(0, true);
  res.true_optimal_nowait_from_0 = optimum(0, false);
  for (const PlanRecord& p : res.plans) {
    if (p.vertices.empty()) {
      res.plan_true_cost.push_back(std::numeric_limits<double>::quiet_NaN());
      res.plan_true_optimum.push_back(std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    const Eigen::MatrixXd threat =
        ThreatLayers(pb, hist, p.ready_tick, ticks.s, static_cast<int>(p.vertices.size()));
    res.plan_true_cost.push_back(planning::TimedPathCost(PlanningProblem(pb, threat, options), p.vertices));
    res.plan_true_optimum.push_back(optimum(p.ready_tick, options.waiting));
  }
  if (!res.plans.empty() && res.plans.back().accepted) res.incurred_cost = res.plan_true_cost.back();
  // Remark 4: the steady state without measurements, and the final path's variance under it.
  try {
    res.p_inf = field::SteadyStateCovariance(setup.dynamics.a, setup.dynamics.q,
                                             Eigen::MatrixXd(0, pb.basis.size()),
                                             Eigen::MatrixXd(0, 0));
    for (auto it = res.plans.rbegin(); it != res.plans.rend(); ++it) {
      if (it->vertices.empty()) continue;  // the last path found (a PlanFail has none)
      res.final_var_p_inf = estimation::PathQuadratic(pb.h, it->vertices, res.p_inf, options.variance);
      break;
    }
  } catch (const std::runtime_error&) {
    res.final_var_p_inf = std::numeric_limits<double>::quiet_NaN();
  }
}

void CollectActorOutcome(const ActorNode& actor, int final_tick, IpastMissionResult* res) {
  res->final_tick = final_tick;
  res->plans = actor.plans();
  res->reconfigs = actor.reconfigs();
  res->arrival_tick = actor.arrival_tick();
  res->measurements_applied = actor.measurements_applied();
  res->dropped_reports = actor.dropped_reports();
  res->membership = actor.membership();
  res->outcome = actor.plan_fail() ? "plan_fail"
                                   : (actor.arrival_tick() >= 0 ? "arrived" : "not_converged");
}

void InitialIpastPlacement(const StaticProblem& pb, const IpastOptions& options,
                           std::vector<int>* sensors, std::vector<int>* bases) {
  IpasOptions io;
  io.n_s = options.n_s;
  io.initial = options.initial;
  io.placement_seed = options.placement_seed;
  std::vector<int> s0 = InitialSensors(pb, io);
  while (static_cast<int>(s0.size()) < options.n_s) s0.push_back(s0.empty() ? pb.start : s0.back());
  s0.resize(options.n_s);
  bases->clear();
  for (int v : s0) bases->push_back(pb.basis.Identify(pb.grid.Position(v)));
  *sensors = std::move(s0);
}

estimation::LocalMeasurement NetworkMeasurement(const StaticProblem& problem,
                                                const SensorReport& report,
                                                const std::vector<SensorCommand>& commands) {
  estimation::LocalMeasurement m;
  m.sigma = problem.noise_std;
  m.h = Eigen::MatrixXd(0, problem.basis.size());
  m.y = Eigen::VectorXd(0);
  const bool recalled = std::any_of(commands.begin(), commands.end(), [&](const SensorCommand& c) {
    return c.sensor_id == report.sensor_id;
  });
  if (!report.has_measurement || recalled || !std::isfinite(report.z) || report.vertex < 0 ||
      report.vertex >= problem.grid.size())
    return m;
  m.h = problem.h.row(report.vertex);
  m.y = Eigen::VectorXd::Constant(1, report.z - problem.offset);
  return m;
}

std::vector<Eigen::Vector2d> NetworkPositions(const StaticProblem& problem,
                                              const std::vector<int>& sensor_vertices,
                                              int actor_vertex) {
  std::vector<Eigen::Vector2d> pos;
  pos.reserve(sensor_vertices.size() + 1);
  for (int v : sensor_vertices) pos.push_back(problem.grid.Position(v));
  pos.push_back(problem.grid.Position(actor_vertex));
  return pos;
}

}  // namespace ipas
