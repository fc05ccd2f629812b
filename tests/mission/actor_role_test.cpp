// The actor's schedule through scripted ports: the barrier on every live sensor's report, what
// a missing, lapsed, late, duplicate or forged report does, rejoining, and a restart from the
// journal, each asserted as the DDS end-to-end tests assert it (tests/cli/fault_test.sh,
// rogue_test.sh), in milliseconds and without DDS.
#include <gtest/gtest.h>

#include <memory>

#include "mission/actor_role.h"
#include "mission/inproc_engine.h"
#include "scripted_ports.h"

namespace ipas {
namespace {

using mission::ActorRole;
using mission::Input;
using mission::Progress;
using test_support::ScriptedActor;

// Plays the field simulator and the sensors for the actor.
struct World {
  explicit World(const mission::MissionSetup& m)
      : field(*m.problem, m.dynamics, m.theta0, m.seed), sensors(m.Sensors()) {}
  SensorReport Report(int id, int k) {
    SensorNode& s = sensors[id];
    return s.Report(k, s.Measures(k) ? field.TrueThreat(s.vertex()) : 0.0);
  }
  // A tick-done the world has had already (a restarted actor sends its last one again) is
  // ignored, as the peers drop it as stale.
  void Apply(const mission::TickDone& d) {
    if (d.tick != applied) return;
    for (const SensorCommand& c : d.commands) sensors[c.sensor_id].OnCommand(c);
    field.Advance();
    ++applied;
  }
  int applied = 0;  // tick-dones applied
  FieldNode field;
  std::vector<SensorNode> sensors;
};

struct Harness {
  explicit Harness(bool faults = false, const std::string& file = "ipast_illustrative.yaml")
      : m(test_support::MissionOf(file)) {
    m.faults_present = faults;
    m.report_timeout_s = 1.0;
    world = std::make_unique<World>(m);
  }
  void Start(bool journaled = false) {
    ports.journaled = journaled;
    actor = std::make_unique<ActorRole>(m, ports, mission::ActorRoleOptions{});
  }
  // The reports of tick k from `ids`.
  void Send(int k, std::initializer_list<int> ids) {
    for (int id : ids) ports.reports.push_back({world->Report(id, k), id});
  }
  void SendAll(int k) {
    for (int id = 0; id < m.n_s; ++id) ports.reports.push_back({world->Report(id, k), id});
  }
  // Advances; when tick k's tick-done came out, the world takes its commands.
  Progress Step() {
    const std::size_t before = ports.done.size();
    Progress p = actor->Advance();
    while (!p.finished && p.wait.input == Input::kNone) p = actor->Advance();  // a tick's yield
    for (std::size_t i = before; i < ports.done.size(); ++i) world->Apply(ports.done[i]);
    return p;
  }
  mission::MissionSetup m;
  std::unique_ptr<World> world;
  ScriptedActor ports;
  std::unique_ptr<ActorRole> actor;
};

TEST(ActorRole, WaitsForEveryLiveSensorThenPublishesTheTick) {
  Harness h;
  h.Start();
  h.Send(0, {0});
  Progress p = h.Step();
  ASSERT_FALSE(p.finished);
  EXPECT_EQ(p.wait.input, Input::kReports);
  EXPECT_EQ(p.wait.key, 0);
  EXPECT_EQ(p.wait.peer, mission::Peer::kField);
  EXPECT_TRUE(h.ports.done.empty());
  h.Send(0, {1});
  p = h.Step();
  ASSERT_EQ(h.ports.done.size(), 1u);
  EXPECT_EQ(h.ports.done[0].tick, 0);
  EXPECT_EQ(p.wait.key, 1);  // now waiting for tick 1
  // The live status says where the actor is, as the tick-done does.
  ASSERT_EQ(h.ports.status.size(), 1u);
  EXPECT_EQ(h.ports.status[0].tick, 0);
  EXPECT_EQ(h.ports.status[0].actor_vertex, h.ports.done[0].actor_vertex);
  EXPECT_EQ(h.ports.status[0].actor_vertex, h.m.problem->start);
}

TEST(ActorRole, AMissingReportWithoutAFaultsSectionEndsTheMission) {
  Harness h;
  h.Start();
  h.Send(0, {0});
  h.Step();
  h.actor->WaitEnded(mission::WaitEnd::kExpired, mission::Peer::kNone);
  EXPECT_EQ(h.actor->failure(), "reports missing for tick 0");
  EXPECT_TRUE(h.actor->Advance().finished);
}

TEST(ActorRole, AMissingReportLosesTheSensorAndItsReturnBringsItBack) {
  Harness h(/*faults=*/true);
  h.Start();
  h.SendAll(0);
  h.Step();
  h.Send(1, {0});
  Progress p = h.Step();
  ASSERT_FALSE(p.finished);
  EXPECT_EQ(p.wait.bound_s, 1.0);  // faults.report_timeout
  h.actor->WaitEnded(mission::WaitEnd::kExpired, mission::Peer::kNone);
  p = h.Step();
  ASSERT_EQ(h.ports.done.size(), 2u);
  EXPECT_TRUE(h.ports.log.Warned("sensor 1 lost at tick 1: no report within 1 s"));
  EXPECT_FALSE(h.actor->core().SensorAlive(1));
  // Tick 2 does not wait for the lost sensor.
  h.Send(2, {0});
  p = h.Step();
  ASSERT_EQ(h.ports.done.size(), 3u);
  // Its report of tick 3 brings it back.
  h.world->Report(1, 2);  // the sensor's own tick 2 (never delivered)
  h.SendAll(3);
  h.Step();
  ASSERT_EQ(h.ports.done.size(), 4u);
  EXPECT_TRUE(h.ports.log.Warned("sensor 1 back at tick 3"));
  EXPECT_TRUE(h.actor->core().SensorAlive(1));
}

TEST(ActorRole, ALapsedReportWriterIsNotWaitedFor) {
  Harness h(/*faults=*/true);
  h.Start();
  h.SendAll(0);
  h.Step();
  h.ports.lapsed.insert(1);  // sensor 1's writer (its process died)
  h.Send(1, {0});
  h.Step();
  ASSERT_EQ(h.ports.done.size(), 2u);  // no wait
  EXPECT_TRUE(h.ports.log.Warned("sensor 1 lost at tick 1: no report, its liveliness lapsed"));
}

// Every tick-done from the loss on lists the dropped sensor (the field writes it nothing); its
// presence report (no measurement: it has no sample) brings it back.
TEST(ActorRole, TickDonesListADroppedSensorUntilItsPresenceBringsItBack) {
  Harness h(/*faults=*/true);
  h.Start();
  h.SendAll(0);
  h.Step();
  ASSERT_EQ(h.ports.done.size(), 1u);
  EXPECT_TRUE(h.ports.done[0].dropped.empty());
  h.Send(1, {0});
  h.Step();
  h.actor->WaitEnded(mission::WaitEnd::kExpired, mission::Peer::kNone);
  h.Step();
  ASSERT_EQ(h.ports.done.size(), 2u);
  EXPECT_FALSE(h.actor->core().SensorAlive(1));
  EXPECT_EQ(h.ports.done[1].dropped, std::vector<int>{1});
  for (int k = 2; k <= 3; ++k) {
    h.Send(k, {0});
    h.Step();
    ASSERT_EQ(h.ports.done.size(), static_cast<std::size_t>(k + 1));
    EXPECT_EQ(h.ports.done[k].dropped, std::vector<int>{1}) << "tick " << k;
  }
  h.world->Report(1, 1);  // the sensor's own tick 1 (never delivered)
  h.Send(4, {0});
  h.ports.reports.push_back({h.world->sensors[1].Presence(4), 1});
  h.Step();
  ASSERT_EQ(h.ports.done.size(), 5u);
  EXPECT_TRUE(h.actor->core().SensorAlive(1));
  EXPECT_TRUE(h.ports.log.Warned("sensor 1 back at tick 4"));
  EXPECT_TRUE(h.ports.done[4].dropped.empty());
}

TEST(ActorRole, LateDuplicateFutureAndForgedReportsAreRefusedAndCounted) {
  Harness h;
  h.Start();
  h.SendAll(0);
  const SensorReport first = h.ports.reports.front().sample;
  h.Step();
  // Tick 1: the tick-0 report again (a replay), a late one with a fresh number, a future one
  // and one from where sensor 1 was not sent.
  h.ports.reports.push_back({first, 0});
  SensorReport late = h.world->Report(0, 1);
  SensorReport genuine0 = late;
  late.tick = 0;
  h.ports.reports.push_back({late, 0});
  SensorReport future = h.world->Report(1, 1);
  SensorReport genuine1 = future;
  future.tick = 2;
  h.ports.reports.push_back({future, 1});
  SensorReport forged = genuine1;
  forged.seq += 5;
  forged.vertex = (forged.vertex + 1) % h.m.problem->grid.size();
  forged.has_measurement = false;
  forged.state = SensorState::kIdle;
  h.ports.reports.push_back({forged, 1});
  Progress p = h.Step();
  EXPECT_FALSE(p.finished);
  EXPECT_EQ(h.ports.done.size(), 1u) << "tick 1 must still wait for the genuine reports";
  const RejectCounter& c = h.actor->inbound().counter();
  EXPECT_EQ(c.count(Reject::kDuplicate), 1u);
  EXPECT_EQ(c.count(Reject::kStaleTick), 1u);
  EXPECT_EQ(c.count(Reject::kFutureTick), 1u);
  EXPECT_EQ(c.count(Reject::kInconsistent), 1u);
  // The genuine ones still complete the tick: no refused copy took their numbers.
  h.ports.reports.push_back({genuine0, 0});
  h.ports.reports.push_back({genuine1, 1});
  h.Step();
  EXPECT_EQ(h.ports.done.size(), 2u);
  EXPECT_EQ(h.actor->ledger().taken(), 4u);  // 2 of tick 0, 2 of tick 1
}

TEST(ActorRole, ARestartReplaysTheJournalAndGoesOnAsIfUninterrupted) {
  // The mission through the scripted world; killed at `kill_at` (-1: never), the actor's
  // successor replays the journal and is given the reports' durable history again.
  auto run = [](int kill_at) {
    Harness h;
    if (kill_at >= 0) h.m.faults.push_back({"actor", -1, kill_at, "kill", 0.0});
    h.Start(/*journaled=*/true);
    std::vector<SensorReport> history;
    auto send = [&](int k) {
      for (int id = 0; id < h.m.n_s; ++id) {
        history.push_back(h.world->Report(id, k));
        h.ports.reports.push_back({history.back(), id});
      }
    };
    int k = 0;
    send(0);
    for (;;) {
      const Progress p = h.Step();
      if (h.actor->killed()) {
        EXPECT_EQ(h.ports.strikes.size(), 1u);
        mission::ActorRoleOptions o;
        o.resume = true;
        h.actor = std::make_unique<ActorRole>(h.m, h.ports, o);
        for (const SensorReport& r : history) h.ports.reports.push_back({r, r.sensor_id});
        continue;
      }
      if (p.finished) break;
      EXPECT_EQ(h.world->applied, k + 1) << "the actor waits without a reason at tick " << k;
      if (h.world->applied != k + 1) break;
      send(++k);
    }
    EXPECT_TRUE(h.actor->failure().empty()) << h.actor->failure();
    return h.actor->outcome().ipast;
  };
  const IpastMissionResult clean = run(-1);
  const IpastMissionResult restarted = run(60);
  ASSERT_EQ(restarted.actor_restarts.size(), 1u);
  EXPECT_EQ(restarted.actor_restarts[0].tick, 60);
  EXPECT_EQ(restarted.actor_restarts[0].replayed_ticks, 60);
  ASSERT_EQ(clean.plans.size(), restarted.plans.size());
  for (std::size_t i = 0; i < clean.plans.size(); ++i) {
    EXPECT_EQ(clean.plans[i].vertices, restarted.plans[i].vertices) << i;
    EXPECT_EQ(clean.plans[i].variance, restarted.plans[i].variance) << i;
  }
  EXPECT_EQ(clean.measurements_applied, restarted.measurements_applied);
  ASSERT_EQ(clean.timeline.size(), restarted.timeline.size());
  for (std::size_t i = 0; i < clean.timeline.size(); ++i)
    EXPECT_EQ(clean.timeline[i].var_current, restarted.timeline[i].var_current) << i;
  // The scripted world plays the same mission as the in-process engine.
  const mission::MissionSetup m = test_support::MissionOf("ipast_illustrative.yaml");
  const IpastMissionResult engine = mission::RunInProcess(m.ipast_setup(), m.ipast);
  ASSERT_EQ(engine.plans.size(), clean.plans.size());
  for (std::size_t i = 0; i < clean.plans.size(); ++i)
    EXPECT_EQ(engine.plans[i].vertices, clean.plans[i].vertices) << i;
}

TEST(InProcessEngine, RefusesOptionsTheLoaderWouldRefuse) {
  const mission::MissionSetup m = test_support::MissionOf("ipast_illustrative.yaml");
  IpastOptions bad = m.ipast;
  bad.dt_m = 0.07;  // not a whole number of dt_kf = 0.05 ticks
  try {
    mission::RunInProcess(m.ipast_setup(), bad);
    FAIL() << "accepted dt_m = 0.07";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("dt_m"), std::string::npos) << e.what();
  }
  IpasOptions none;
  none.n_s = 0;
  const mission::MissionSetup s = test_support::MissionOf("ipas_illustrative.yaml");
  EXPECT_THROW(mission::RunInProcess(*s.problem, none, s.theta0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace ipas
