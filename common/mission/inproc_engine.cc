#include "mission/inproc_engine.h"

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>

#include "estimation/consistency.h"
#include "ipas/options_check.h"
#include "mission/actor_role.h"
#include "mission/field_role.h"
#include "mission/memory_ports.h"
#include "mission/sensor_role.h"

namespace ipas::mission {

namespace {

// How many reports per sensor the durable history keeps (the lockstep report writers' depth).
constexpr std::size_t kReportHistory = 16;

// Every queue of one mission; the ports below read and write them.
struct Wires {
  explicit Wires(int n_s)
      : truth(n_s), sensor_done(n_s), history(n_s), consensus(n_s + 1), dead(n_s, false) {}
  std::vector<memory::Queue<TruthSample>> truth;       // field -> sensor k
  std::vector<memory::Queue<TickDone>> sensor_done;    // actor -> sensor k
  memory::Queue<TickDone> field_done;                  // actor -> field
  memory::Queue<PlanRecord> plans;                     // actor -> field
  memory::Queue<FromWriter<SensorReport>> reports;     // sensors -> actor
  std::vector<std::deque<SensorReport>> history;       // each sensor's last reports
  std::vector<memory::Queue<ConsensusEnvelope>> consensus;  // to node i
  std::vector<bool> dead;                              // sensors killed
  memory::Journal journal;
};

class FieldWire final : public FieldPorts {
 public:
  explicit FieldWire(Wires& w) : w_(w) {}
  void Info(const std::string&) override {}
  void Warn(const std::string&) override {}
  std::optional<TickDone> TakeTickDone() override { return w_.field_done.Take(); }
  std::optional<PlanRecord> TakePlan() override { return w_.plans.Take(); }
  bool PublishTruth(const TruthSample& t) override {
    w_.truth[t.sensor_id].Push(t);
    return true;
  }
  bool PublishClock(const ClockTick&) override { return true; }  // lockstep: nobody reads it
  bool ActorGone() override { return false; }

 private:
  Wires& w_;
};

// A sensor's checkpoint kept in memory (faults.sensor_restarts).
class MemoryCheckpoint final : public SensorCheckpointPort {
 public:
  void Save(const SensorCheckpoint& c) override { saved = c; }
  std::optional<SensorCheckpoint> saved;
};

class SensorWire final : public SensorPorts {
 public:
  SensorWire(Wires& w, int id, bool checkpointed)
      : w_(w), id_(id), consensus_(&w.consensus, id), checkpointed_(checkpointed) {}
  void Info(const std::string&) override {}
  void Warn(const std::string&) override {}
  void Strike(const SensorFault& f) override {
    if (f.kind == "kill") w_.dead[id_] = true;  // a stop (wall time) is not modelled here
  }
  std::optional<TickDone> TakeTickDone() override { return w_.sensor_done[id_].Take(); }
  std::optional<TruthSample> TakeTruth() override { return w_.truth[id_].Take(); }
  std::optional<ClockTick> TakeClock() override { return std::nullopt; }
  bool PublishReport(const SensorReport& r) override {
    w_.reports.Push({r, id_});
    std::deque<SensorReport>& h = w_.history[id_];
    h.push_back(r);
    if (h.size() > kReportHistory) h.pop_front();
    return true;
  }
  ConsensusPort* Consensus() override { return &consensus_; }
  SensorCheckpointPort* Checkpoint() override { return checkpointed_ ? &checkpoint : nullptr; }
  // The restarted sensor's report writer is a new one: not lapsed.
  void Restarted() { w_.dead[id_] = false; }
  MemoryCheckpoint checkpoint;

 private:
  Wires& w_;
  int id_;
  memory::Consensus consensus_;
  bool checkpointed_;
};

class ActorWire final : public ActorPorts {
 public:
  ActorWire(Wires& w, int n_s, bool journaled)
      : w_(w), n_s_(n_s), journaled_(journaled), consensus_(&w.consensus, n_s) {}
  void Info(const std::string&) override {}
  void Warn(const std::string&) override {}
  void Strike(const SensorFault&) override {}  // the engine restarts the actor
  std::optional<FromWriter<SensorReport>> TakeReport() override { return w_.reports.Take(); }
  std::optional<ClockTick> TakeClock() override { return std::nullopt; }
  bool WriterLapsed(long writer) override { return w_.dead.at(static_cast<std::size_t>(writer)); }
  bool PublishPlan(const PlanRecord& p) override {
    w_.plans.Push(p);
    return true;
  }
  bool PublishTickDone(const TickDone& d) override {
    w_.field_done.Push(d);
    for (int k = 0; k < n_s_; ++k) w_.sensor_done[k].Push(d);
    return true;
  }
  ConsensusPort* Consensus() override { return &consensus_; }
  JournalPort* Journal() override { return journaled_ ? &w_.journal : nullptr; }
  bool Rejoin(int, bool) override {
    // The successor is given the reports' durable history again; its ledger refuses those it
    // had taken.
    memory::Queue<FromWriter<SensorReport>> again;
    for (int k = 0; k < n_s_; ++k)
      for (const SensorReport& r : w_.history[k]) again.Push({r, k});
    while (std::optional<FromWriter<SensorReport>> r = w_.reports.Take()) {
    }
    w_.reports = std::move(again);
    return true;
  }

 private:
  Wires& w_;
  int n_s_;
  bool journaled_;
  memory::Consensus consensus_;
};

// Every role of the mission and the order they are advanced in.
class Mission {
 public:
  Mission(const MissionSetup& m, const std::vector<int>* watch)
      : m_(m), watch_(watch), wires_(m.n_s), field_ports_(wires_), restarted_(m.n_s, 0) {
    journaled_ = std::any_of(m.faults.begin(), m.faults.end(), [](const SensorFault& f) {
      return f.actor() && f.kind == "kill";
    });
    field_ = std::make_unique<FieldRole>(m, field_ports_, RoleOptions{});
    std::vector<SensorNode> nodes = m.Sensors();
    for (int k = 0; k < m.n_s; ++k) {
      sensor_ports_.push_back(std::make_unique<SensorWire>(wires_, k, m.sensor_restarts > 0));
      sensors_.push_back(std::make_unique<SensorRole>(m, nodes[k], *sensor_ports_[k], RoleOptions{}));
    }
    actor_ports_ = std::make_unique<ActorWire>(wires_, m.n_s, journaled_);
    actor_ = std::make_unique<ActorRole>(m, *actor_ports_, ActorRoleOptions{}, watch);
  }

  // Advances every role in turn until all have finished; `after` runs after every role's turn.
  template <class After>
  void Run(After after) {
    std::vector<bool> done(m_.n_s + 2, false);  // field, sensors, actor
    for (;;) {
      bool moved = false;
      auto turn = [&](auto& role, std::size_t slot) {
        if (done[slot]) return;
        const long before = role.progress();
        const Progress p = role.Advance();
        if (!role.failure().empty()) throw std::logic_error("in-process mission: " + role.failure());
        moved = moved || p.finished || role.progress() > before + 1;
        done[slot] = p.finished;
        if (slot == done.size() - 1) actor_waiting_for_reports_ = !p.finished && p.wait.input == Input::kReports;
        after();
      };
      turn(*field_, 0);
      for (std::size_t k = 0; k < sensors_.size(); ++k) {
        turn(*sensors_[k], k + 1);
        if (sensors_[k]->killed() && restarted_[k] < m_.sensor_restarts) {
          // Restarted from its checkpoint, as the launcher restarts a sensor process.
          RoleOptions o;
          o.incarnation = ++restarted_[k];
          SensorWire& ports = *sensor_ports_[k];
          ports.Restarted();
          sensors_[k] = std::make_unique<SensorRole>(m_, m_.Sensors()[k], ports, o,
                                                     &*ports.checkpoint.saved);
          done[k + 1] = false;
          moved = true;
        }
      }
      turn(*actor_, sensors_.size() + 1);
      if (actor_->killed()) {
        // Restarted from its checkpoint, as the launcher restarts an actor process.
        ActorRoleOptions o;
        o.resume = true;
        o.checkpoint_where = "memory";
        actor_ = std::make_unique<ActorRole>(m_, *actor_ports_, o, watch_);
        done.back() = false;
        moved = true;
      }
      if (std::all_of(done.begin(), done.end(), [](bool d) { return d; })) return;
      if (moved) continue;
      // Nothing can happen until a bound passes: the actor's wait for reports ends (a sensor
      // that was killed is lost, as a distributed actor finds after faults.report_timeout).
      if (actor_waiting_for_reports_) {
        actor_->WaitEnded(WaitEnd::kExpired, Peer::kNone);
        if (!actor_->failure().empty())
          throw std::logic_error("in-process mission: " + actor_->failure());
        continue;
      }
      throw std::logic_error("in-process mission: no role can go on at tick " +
                             std::to_string(actor_->tick()));
    }
  }

  const FieldRole& field() const { return *field_; }
  const ActorRole& actor() const { return *actor_; }
  ActorRole& actor() { return *actor_; }
  const std::vector<std::unique_ptr<SensorRole>>& sensors() const { return sensors_; }

 private:
  const MissionSetup& m_;
  const std::vector<int>* watch_;
  bool journaled_ = false, actor_waiting_for_reports_ = false;
  Wires wires_;
  FieldWire field_ports_;
  std::vector<std::unique_ptr<SensorWire>> sensor_ports_;
  std::unique_ptr<ActorWire> actor_ports_;
  std::unique_ptr<FieldRole> field_;
  std::vector<std::unique_ptr<SensorRole>> sensors_;
  std::vector<int> restarted_;  // each sensor's restarts so far
  std::unique_ptr<ActorRole> actor_;
};

// The referee's per-tick view (only one process can have it): at the end of tick k, once the
// actor has recorded tick k and every live sensor has finished tick k's network step.
class TickWatcher {
 public:
  TickWatcher(const MissionSetup& m, const Mission& mission, const IpastObserver& observer,
              IpastMissionResult* res)
      : m_(m), mission_(mission), observer_(observer), res_(res) {}

  void Check() {
    const ActorRole& actor = mission_.actor();
    while (next_ < actor.ticks_ended() && Ready()) Observe(next_++);
  }

 private:
  bool Ready() const {
    if (!m_.networked()) return true;
    for (const auto& s : mission_.sensors())
      if (!s->killed() && s->filter()->steps() <= next_) return false;
    return true;
  }

  void Observe(int k) {
    const ActorRole& actor = mission_.actor();
    const ActorNode* node = actor.core().node();
    const Eigen::VectorXd& truth = mission_.field().truth().field()->history().at(k);
    EstimationPoint ep;
    ep.tick = k;
    IpastTickView view;
    view.tick = k;
    view.actor = node;
    view.truth = &truth;
    std::vector<const estimation::NetworkNode*> filters;
    std::vector<estimation::LocalMeasurement> measurements;
    if (m_.networked()) {
      long bytes = 0, messages = 0;
      for (const auto& s : mission_.sensors()) {
        filters.push_back(s->filter());
        measurements.push_back(s->consensus().measurement());
        messages += s->filter()->messages_sent();
        bytes += s->filter()->bytes_sent();
      }
      const estimation::NetworkNode& own = node->filter().node();
      measurements.push_back(actor.consensus().measurement());
      messages += own.messages_sent();
      bytes += own.bytes_sent();
      ep.messages = messages - messages_;
      ep.bytes = bytes - bytes_;
      messages_ = messages;
      bytes_ = bytes;
      const estimation::NetworkTopology& topology = actor.consensus().topology();
      for (int i = 0; i < topology.graph.size(); ++i) ep.isolated += topology.graph.Degree(i) == 0;
      for (const auto& s : mission_.sensors())
        if (s->resumed_at() == k && s->consensus().transfer().step == k - 1)
          view.transfers.emplace_back(s->id(), s->consensus().transfer().prior);
      view.sensor_filters = &filters;
      view.topology = &topology;
      view.measurements = &measurements;
    }
    ep.rmse = estimation::Rmse(node->filter().theta(), truth);
    ep.nees = estimation::Nees(node->filter().theta(), node->filter().covariance(), truth);
    res_->estimation.push_back(ep);
    if (observer_) observer_(view);
  }

  const MissionSetup& m_;
  const Mission& mission_;
  const IpastObserver& observer_;
  IpastMissionResult* res_;
  int next_ = 0;
  long messages_ = 0, bytes_ = 0;
};

}  // namespace

IpastMissionResult RunInProcess(const IpastSetup& setup, const IpastOptions& options,
                                const std::vector<int>* watch, const IpastObserver& observer) {
  RequireValid(options);  // options built in code get the loader's checks too
  const MissionSetup m = IpastMission(setup, options);
  Mission mission(m, watch);
  IpastMissionResult res;
  TickWatcher watcher(m, mission, observer, &res);
  mission.Run([&] { watcher.Check(); });
  std::vector<EstimationPoint> estimation = std::move(res.estimation);
  res = mission.actor().outcome().ipast;
  res.estimation = std::move(estimation);
  res.faults = setup.faults;
  const IpastMissionResult& ref = mission.field().scores().ipast;
  res.incurred_cost = ref.incurred_cost;
  res.true_optimal_wait_from_0 = ref.true_optimal_wait_from_0;
  res.true_optimal_nowait_from_0 = ref.true_optimal_nowait_from_0;
  res.plan_true_cost = ref.plan_true_cost;
  res.plan_true_optimum = ref.plan_true_optimum;
  res.nonpositive_ticks = ref.nonpositive_ticks;
  res.p_inf = ref.p_inf;
  res.final_var_p_inf = ref.final_var_p_inf;
  res.node_messages.assign(m.n_s + 1, 0);
  res.node_bytes.assign(m.n_s + 1, 0);
  if (m.networked()) {
    for (int i = 0; i <= m.n_s; ++i) {
      const estimation::NetworkNode& n =
          i < m.n_s ? *mission.sensors()[i]->filter()
                    : mission.actor().core().node()->filter().node();
      res.node_messages[i] = n.messages_sent();
      res.node_bytes[i] = n.bytes_sent();
    }
  }
  return res;
}

StaticMissionResult RunInProcess(const StaticProblem& problem, const IpasOptions& options,
                                 const Eigen::VectorXd& theta_true, std::uint64_t noise_seed,
                                 const ScoredObserver& observer) {
  RequireValid(options);
  const MissionSetup m = StaticMission(problem, options, theta_true, noise_seed);
  Mission mission(m, nullptr);
  mission.Run([] {});
  StaticMissionResult out = mission.field().scores().stat;
  out.ipas = mission.actor().outcome().ipas;
  if (observer)
    for (std::size_t i = 0; i < out.ipas.iterations.size() && i < out.scores.size(); ++i)
      observer(out.ipas.iterations[i], out.scores[i]);
  return out;
}

}  // namespace ipas::mission
