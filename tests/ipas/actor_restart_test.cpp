// The actor killed and restarted from its checkpoint in the in-process engine (at chosen ticks,
// with sensor kills, in a mission that fails to plan, from the scenario file's faults): the
// mission must come out exactly as it would have without the kills.
#include "mission/inproc_engine.h"
#include "actor_journal_support.h"

namespace ipas {
namespace {

using namespace test_support;

TEST(ActorRestart, KilledActorsResumeAndTheMissionIsUnchanged) {
  Fixture f;
  const IpastOptions& o = f.sc.ipast;
  std::vector<const ActorNode*> clean_actor;
  const IpastMissionResult clean = mission::RunInProcess(
      f.setup, o, nullptr, [&](const IpastTickView& v) { clean_actor.push_back(v.actor); });
  ASSERT_EQ(clean.outcome, "arrived");
  ASSERT_GE(clean.plans.size(), 2u);
  ASSERT_TRUE(clean.actor_restarts.empty());
  // Without a kill the actor is one node throughout.
  EXPECT_EQ(std::set<const ActorNode*>(clean_actor.begin(), clean_actor.end()).size(), 1u);

  // Kills: the first tick, before planning, at the tick the first plan comes in, during the
  // first reconfiguration, when it is done, on consecutive ticks, during the execution of the
  // accepted plan and at the arrival tick (the last one).
  const std::set<int> kills = {1,
                               clean.plans[0].start_tick,
                               clean.plans[0].ready_tick,
                               37,
                               clean.reconfigs[0].done_tick,
                               150,
                               151,
                               clean.plans.back().ready_tick + 7,
                               clean.arrival_tick};
  ASSERT_LT(clean.plans.back().ready_tick + 7, clean.arrival_tick);
  IpastSetup setup = f.setup;
  for (int k : kills) setup.faults.push_back(ActorKill(k));
  std::vector<const ActorNode*> actor;
  const IpastMissionResult r =
      mission::RunInProcess(setup, o, nullptr, [&](const IpastTickView& v) { actor.push_back(v.actor); });
  ExpectSameMission(clean, r);
  ASSERT_EQ(r.actor_restarts.size(), kills.size());
  std::size_t i = 0;
  for (int k : kills) {
    EXPECT_EQ(r.actor_restarts[i].tick, k);
    EXPECT_EQ(r.actor_restarts[i].resumed_from, k - 1);
    EXPECT_EQ(r.actor_restarts[i].replayed_ticks, k);
    ++i;
  }
  // A fresh node took over at each kill tick, and only there.
  ASSERT_EQ(actor.size(), clean_actor.size());
  for (std::size_t t = 1; t < actor.size(); ++t)
    EXPECT_EQ(actor[t] != actor[t - 1], kills.count(static_cast<int>(t)) > 0) << "tick " << t;
  EXPECT_EQ(r.faults.size(), kills.size());
}

TEST(ActorRestart, AKillAtTickZeroResumesFromNothing) {
  Fixture f;
  IpastOptions o = f.sc.ipast;
  o.t_final = 12.0;  // shorter, not arrived
  const IpastMissionResult clean = mission::RunInProcess(f.setup, o);
  IpastSetup setup = f.setup;
  setup.faults = {ActorKill(0)};
  const IpastMissionResult r = mission::RunInProcess(setup, o);
  ExpectSameMission(clean, r);
  ASSERT_EQ(r.actor_restarts.size(), 1u);
  EXPECT_EQ(r.actor_restarts[0].tick, 0);
  EXPECT_EQ(r.actor_restarts[0].resumed_from, -1);
  EXPECT_EQ(r.actor_restarts[0].replayed_ticks, 0);
}

TEST(ActorRestart, ActorAndSensorKillsTogetherEqualTheSensorKillAlone) {
  Fixture f;
  const IpastOptions& o = f.sc.ipast;
  const IpastMissionResult clean = mission::RunInProcess(f.setup, o);
  IpastSetup sensor_only = f.setup;
  sensor_only.faults = {SensorKill(1, 100)};
  const IpastMissionResult s = mission::RunInProcess(sensor_only, o);
  // The sensor kill matters (else the comparison below would prove little).
  ASSERT_EQ(s.membership.size(), 1u);
  EXPECT_EQ(s.membership[0].tick, 100);
  EXPECT_EQ(s.membership[0].sensor_id, 1);
  EXPECT_FALSE(s.membership[0].alive);
  EXPECT_EQ(s.membership[0].reason, kNoReport);
  EXPECT_LT(s.measurements_applied, clean.measurements_applied);
  ASSERT_FALSE(s.plans.empty());

  IpastSetup both = sensor_only;
  // Before the sensor kill, at its tick, just after, and late in the mission.
  const std::vector<int> kills = {60, 100, 101, 230, s.plans.back().ready_tick + 3};
  for (int k : kills) both.faults.push_back(ActorKill(k));
  const IpastMissionResult r = mission::RunInProcess(both, o);
  ExpectSameMission(s, r);
  ASSERT_EQ(r.actor_restarts.size(), kills.size());
  for (std::size_t i = 0; i < kills.size(); ++i) {
    EXPECT_EQ(r.actor_restarts[i].tick, kills[i]);
    EXPECT_EQ(r.actor_restarts[i].resumed_from, kills[i] - 1);
    EXPECT_EQ(r.actor_restarts[i].replayed_ticks, kills[i]);
  }
}

TEST(ActorRestart, APlanFailMissionIsReproduced) {
  Fixture f;
  IpastOptions o = f.sc.ipast;
  o.t_final = 5.0;  // too short: the first plan fails (ipast_test's case)
  const IpastMissionResult clean = mission::RunInProcess(f.setup, o);
  ASSERT_EQ(clean.outcome, "plan_fail");
  IpastSetup setup = f.setup;
  setup.faults = {ActorKill(3), ActorKill(clean.plans[0].ready_tick)};
  const IpastMissionResult r = mission::RunInProcess(setup, o);
  ExpectSameMission(clean, r);
  EXPECT_EQ(r.actor_restarts.size(), 2u);
}

TEST(ActorRestart, TheScenarioFileDrivesTheRestarts) {
  // faults from YAML (process: actor) reach the engine as actor kills.
  const std::string file = std::string(IPAS_SOURCE_DIR) + "/configs/ipast_illustrative.yaml";
  const config::Scenario sc = config::ParseScenario(
      ReadAll(file) + "faults:\n  actor_restarts: 2\n  inject:\n"
                      "    - {process: actor, tick: 37}\n    - {sensor: 0, tick: 90}\n"
                      "    - {process: actor, tick: 200}\n",
      file);
  ASSERT_EQ(sc.faults.inject.size(), 3u);
  Fixture f(sc);
  Fixture plain;
  plain.setup.faults = {SensorKill(0, 90)};
  const IpastMissionResult want = mission::RunInProcess(plain.setup, plain.sc.ipast);
  f.setup.faults = sc.faults.inject;
  const IpastMissionResult r = mission::RunInProcess(f.setup, f.sc.ipast);
  ExpectSameMission(want, r);
  ASSERT_EQ(r.actor_restarts.size(), 2u);
  EXPECT_EQ(r.actor_restarts[0].tick, 37);
  EXPECT_EQ(r.actor_restarts[1].tick, 200);
  EXPECT_EQ(r.actor_restarts[1].replayed_ticks, 200);
}

}  // namespace
}  // namespace ipas
