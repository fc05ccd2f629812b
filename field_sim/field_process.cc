#include "field_sim/field_process.h"

#include <algorithm>
#include <chrono>
#include <memory>
#include <thread>
#include <vector>

#include <spdlog/spdlog.h>

#include "config/mission_setup.h"
#include "mission/field_role.h"
#include "record/ipast_json.h"
#include "runtime/driver.h"
#include "runtime/held_reader.h"
#include "runtime/process.h"
#include "runtime/wire.h"
#include "transport/reader.h"
#include "transport/shutdown.h"
#include "transport/writer.h"
#include "util/file_write.h"

namespace ipas::field_sim {

namespace {

using Clock = std::chrono::steady_clock;
namespace tr = ipas::transport;
using runtime::Seconds;

// The field simulator's DDS ports: a truth writer per sensor, the clock writer, the tick-done
// and plan readers.
class Ports final : public runtime::Logged<mission::FieldPorts>, public runtime::WaitPort {
 public:
  Ports(const tr::Participant& part, int n_s, bool realtime, double dt_kf, double factor)
      : clock_w(part, tr::kClockTickTopic, tr::kStreamWriterProfile),
        done_r(part, tr::kActorTickDoneTopic,
               realtime ? tr::kStreamReaderProfile : tr::kDurableReaderProfile),
        plan_r(part, tr::kPlanTopic, tr::kStreamReaderProfile),
        dt_kf_(dt_kf),
        factor_(factor) {
    // Lockstep: TRANSIENT_LOCAL, so that a restarted sensor (a late joiner) is given the sample
    // of the tick it resumes at.
    for (int id = 0; id < n_s; ++id)
      truth_w.push_back(std::make_unique<tr::Writer<msg::TruthSample>>(
          part, tr::TruthSampleTopic(id),
          realtime ? tr::kStreamWriterProfile : tr::kDurableWriterProfile));
  }

  std::optional<mission::TickDone> TakeTickDone() override {
    std::optional<msg::ActorTickDone> d = done_r.Take();
    if (!d) return std::nullopt;
    return runtime::FromWire(*d);
  }
  std::optional<PlanRecord> TakePlan() override {
    std::optional<msg::Plan> p = plan_r.Take();
    if (!p) return std::nullopt;
    return runtime::FromWire(*p);
  }
  bool PublishTruth(const mission::TruthSample& t) override {
    return truth_w[t.sensor_id]->Write(runtime::ToWire(t));
  }
  bool PublishClock(const mission::ClockTick& c) override { return clock_w.Write(runtime::ToWire(c)); }
  bool ActorGone() override { return actor_watch_.Gone(done_r.alive_writers(), runtime::kGoneGrace); }
  void TickBegan(int) override {
    const Clock::time_point now = Clock::now();
    if (!tick_us.empty()) period_us.push_back(std::chrono::duration<double, std::micro>(now - t_tick_).count());
    t_tick_ = now;
  }
  void TickTaken(int) override {
    tick_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t_tick_).count());
  }
  void TicksOver(int) override {
    ticks_wall_s = std::chrono::duration<double>(Clock::now() - t_first).count();
  }

  bool Await(mission::Input in, std::chrono::milliseconds slice) override {
    // After the stop: the plans, and the realtime actor's last tick-dones.
    if (in == mission::Input::kPlans)
      return plan_r.Await(std::chrono::milliseconds(10)) || done_r.queued() > 0;
    return done_r.Await(slice);
  }
  std::size_t Queued(mission::Input in) override {
    return in == mission::Input::kPlans ? plan_r.queued() : done_r.queued();
  }
  int AliveWriters(mission::Peer) override { return done_r.alive_writers(); }
  Clock::time_point TickTime(int k) override {
    return t_first + std::chrono::duration_cast<Clock::duration>(Seconds(k * dt_kf_ / factor_));
  }

  std::vector<std::unique_ptr<tr::Writer<msg::TruthSample>>> truth_w;
  tr::Writer<msg::ClockTick> clock_w;
  runtime::HeldReader<msg::ActorTickDone> done_r;
  runtime::HeldReader<msg::Plan> plan_r;
  Clock::time_point t_first;
  std::vector<double> tick_us;  // lockstep, per tick: first truth sample written to tick-done
  // Lockstep, per tick after the first: one tick's start to the next's (the whole cycle the
  // field sees, its own work between a tick-done and the next samples included).
  std::vector<double> period_us;
  double ticks_wall_s = 0.0;

 private:
  double dt_kf_, factor_;
  Clock::time_point t_tick_;
  runtime::PeerWatch actor_watch_;
};

nlohmann::json Record(const mission::MissionSetup& m, const mission::FieldRole& role, Ports& ports,
                      const runtime::ProcessOptions& o) {
  nlohmann::json out = m.is_static ? record::StaticRefereeToJson(role.scores().stat)
                                   : record::RefereeToJson(role.scores().ipast);
  const bool realtime = o.realtime_factor > 0.0;
  out["ticks_wall_s"] = ports.ticks_wall_s;  // tick 0 to the last tick-done: the lockstep itself
  out["ticks"] = role.last_tick() + 1;
  out["time_mode"] = realtime ? "realtime" : "lockstep";
  out["mission_id"] = o.mission;
  out["dropped_samples"] = role.inbound().ToJson();
  // Truth samples written per sensor, and those withheld from sensors the mission had dropped.
  out["truth_written"] = role.written();
  out["truth_withheld"] = role.withheld();
  if (realtime) out["realtime_factor"] = o.realtime_factor;
  for (auto [v, key] : {std::pair{&ports.tick_us, "tick_wall_us"}, {&ports.period_us, "tick_period_wall_us"}}) {
    std::vector<double>& t = *v;
    if (t.empty()) continue;
    std::sort(t.begin(), t.end());
    out[std::string(key) + "_median"] = t[t.size() / 2];
    out[std::string(key) + "_p90"] = t[t.size() * 9 / 10];
  }
  return out;
}

}  // namespace

int Run(const config::Scenario& sc, const runtime::ProcessOptions& o) {
  const mission::MissionSetup m = config::MakeMission(sc);
  const bool realtime = o.realtime_factor > 0.0;
  tr::Participant part(runtime::Participant(o));
  Ports ports(part, m.n_s, realtime, sc.ipast.dt_kf, o.realtime_factor);
  for (int id = 0; id < m.n_s; ++id)
    if (!ports.truth_w[id]->WaitForMatched(1, Seconds(o.wait_s)))
      return runtime::FailWith("sensor " + std::to_string(id) + " did not subscribe in time");
  if (!ports.clock_w.WaitForMatched(m.n_s + 1, Seconds(o.wait_s)))
    return runtime::FailWith("participants did not subscribe to the clock in time");
  spdlog::info("{} sensors and the actor matched; ticks 0..{}", m.n_s, m.final_tick);
  if (o.start_delay_s > 0.0) {
    spdlog::info("holding tick 0 for {} s (--start-delay)", o.start_delay_s);
    const auto until = Clock::now() + Seconds(o.start_delay_s);
    while (Clock::now() < until && !tr::ShutdownRequested())
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  mission::RoleOptions ro;
  ro.wait_s = o.wait_s;
  ro.realtime = realtime;
  ro.actor_grace_s = runtime::ActorGrace(sc);
  mission::FieldRole role(m, ports, ro);
  ports.t_first = Clock::now();
  const int rc = runtime::Drive(role, ports);
  if (rc != 0) return rc;
  spdlog::info("ticks 0..{} in {:.3f} s wall", role.last_tick(), ports.ticks_wall_s);
  if (role.inbound().counter().total() > 0)
    spdlog::warn("dropped samples: {}", role.inbound().counter().Summary());
  // The referee's work is done: its output first, so that a failure while leaving (a Fast DDS
  // assertion as peers go, under load) cannot take a finished mission's scores with it.
  util::WriteFileAtomically(o.out, Record(m, role, ports, o).dump() + "\n");
  spdlog::info("referee: {} plans scored", role.plans_scored());
  ports.clock_w.WaitForAcknowledgments(Seconds(std::min(o.wait_s, runtime::kAckBound)));
  return 0;
}

}  // namespace ipas::field_sim
