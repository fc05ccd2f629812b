// Sensors killed and restarted from their checkpoints (faults.sensor_restarts): the node's state
// carried exactly (noise stream included, through the checkpoint's JSON), the checkpoint's
// refusals, the ledger's incarnations, and whole in-process missions with sensor kills (with and
// without restarts left, with the actor killed too) against the clean mission.
#include <map>

#include <nlohmann/json.hpp>

#include "mission/inproc_engine.h"
#include "mission/sensor_checkpoint.h"
#include "actor_journal_support.h"

namespace ipas {
namespace {

using namespace test_support;

SensorReport Incarnated(int id, int seq, int incarnation, int tick = 0) {
  SensorReport r = MakeReport(id, seq, tick);
  r.incarnation = incarnation;
  return r;
}

TEST(SensorRestartLedger, TakesTheFirstReportOfANewIncarnationAndRefusesTheOldOnes) {
  ReportLedger ledger(2);
  for (int seq = 0; seq < 3; ++seq) ledger.Take(Incarnated(1, seq, 0, seq));
  EXPECT_TRUE(ledger.restarts().empty());
  // The restarted sensor goes on from its checkpoint: its report 3 is the next one.
  ASSERT_EQ(ledger.Check(Incarnated(1, 3, 1, 3)), Reject::kOk);
  ledger.Take(Incarnated(1, 3, 1, 3));
  ASSERT_EQ(ledger.restarts().size(), 1u);
  EXPECT_EQ(ledger.restarts()[0].sensor_id, 1);
  EXPECT_EQ(ledger.restarts()[0].tick, 3);
  EXPECT_EQ(ledger.restarts()[0].incarnation, 1);
  EXPECT_EQ(ledger.incarnations(), (std::vector<int>{0, 1}));
  // The dead process's reports, even ones with numbers not yet taken, are refused now.
  EXPECT_EQ(ledger.Check(Incarnated(1, 4, 0, 4)), Reject::kOldIncarnation);
  EXPECT_EQ(ledger.Check(Incarnated(1, 2, 0, 2)), Reject::kOldIncarnation);
  // A copy of a report the predecessor sent and the actor took (a kill after the report left) is
  // a duplicate, and not a restart until a new report is taken.
  ReportLedger l2(1);
  l2.Take(Incarnated(0, 0, 0));
  l2.Take(Incarnated(0, 1, 0));
  EXPECT_EQ(l2.Check(Incarnated(0, 1, 1)), Reject::kDuplicate);
  EXPECT_TRUE(l2.restarts().empty());
  l2.Take(Incarnated(0, 2, 1, 2));
  EXPECT_EQ(l2.restarts().size(), 1u);
  // A later incarnation again; the one before it is refused.
  l2.Take(Incarnated(0, 3, 2, 3));
  EXPECT_EQ(l2.Check(Incarnated(0, 4, 1, 4)), Reject::kOldIncarnation);
  EXPECT_EQ(l2.restarts().size(), 2u);
  EXPECT_STREQ(RejectName(Reject::kOldIncarnation), "old_incarnation");
  // A negative incarnation is malformed.
  ValidationLimits lim;
  lim.n_s = 1;
  lim.n_r = 4;
  lim.n_p = 2;
  lim.max_tick = 10;
  SensorReport bad = Incarnated(0, 0, -1);
  EXPECT_EQ(ValidateReport(bad, lim), Reject::kBadIndex);
  bad.incarnation = 0;
  EXPECT_EQ(ValidateReport(bad, lim), Reject::kOk);
}

// A node saved after an odd number of normal draws (Box-Muller's second value pending), written
// as JSON text and read back, goes on with exactly the reports of the node that was never
// stopped.
TEST(SensorCheckpoint, ANodeRestoredThroughJsonReportsExactlyAsTheUninterruptedOne) {
  SensorNode a(3, 17, 4, 0.3, 1, 1234);
  for (int t = 0; t < 7; ++t) a.Report(t, 0.25 * t);  // 7 measurements: a spare is kept
  ASSERT_TRUE(a.state().noise.has_spare);
  SensorCommand c;
  c.sensor_id = 3;
  c.target_vertex = 42;
  c.assigned_basis = 5;
  c.issued_tick = 7;
  c.arrive_tick = 9;
  a.OnCommand(c);
  mission::SensorCheckpoint cp;
  cp.sensor_id = 3;
  cp.tick = 7;
  cp.incarnation = 0;
  cp.node = a.state();
  cp.commanded = true;
  cp.reports = 7;
  cp.measurements = 7;
  cp.dropped_samples = {{"stale_tick", 2}};
  const std::string text = mission::ToJson(cp).dump();
  const mission::SensorCheckpoint back =
      mission::SensorCheckpointFromJson(nlohmann::json::parse(text), 3, 100);
  EXPECT_EQ(back.tick, 7);
  EXPECT_TRUE(back.commanded);
  EXPECT_EQ(back.dropped_samples, cp.dropped_samples);
  // A fresh node with another seed and place, restored.
  SensorNode b(3, 0, -1, 0.3, 1, 999);
  b.Restore(back.node);
  b.set_incarnation(1);
  for (int t = 7; t < 40; ++t) {
    const SensorReport ra = a.Report(t, 0.1 * t), rb = b.Report(t, 0.1 * t);
    EXPECT_EQ(Bits(ra.z), Bits(rb.z)) << t;
    EXPECT_EQ(ra.seq, rb.seq);
    EXPECT_EQ(ra.vertex, rb.vertex);
    EXPECT_EQ(ra.assigned_basis, rb.assigned_basis);
    EXPECT_EQ(ra.state, rb.state) << t;  // moving until tick 9, then measuring
    EXPECT_EQ(ra.incarnation, 0);
    EXPECT_EQ(rb.incarnation, 1);
  }
}

TEST(SensorCheckpoint, RefusesAnotherSensorsATickOutsideTheMissionAndBrokenFiles) {
  mission::SensorCheckpoint cp;
  cp.sensor_id = 2;
  cp.tick = 50;
  const nlohmann::json good = mission::ToJson(cp);
  EXPECT_NO_THROW(mission::SensorCheckpointFromJson(good, 2, 50));
  auto error = [](const nlohmann::json& j, int id, int final_tick) {
    return ErrorOf([&] { mission::SensorCheckpointFromJson(j, id, final_tick); });
  };
  EXPECT_NE(error(good, 1, 50).find("sensor 2's, not sensor 1's"), std::string::npos);
  EXPECT_NE(error(good, 2, 49).find("outside the mission's [0, 49]"), std::string::npos);
  nlohmann::json j = good;
  j.erase("noise");
  EXPECT_NE(error(j, 2, 50).find("not a sensor checkpoint"), std::string::npos);
  j = good;
  j["noise"] = nlohmann::json::array({1, 2, 3});
  EXPECT_NE(error(j, 2, 50).find("noise"), std::string::npos);
  j = good;
  j["next_seq"] = "seven";
  EXPECT_NE(error(j, 2, 50).find("not a sensor checkpoint"), std::string::npos);
  j = good;
  j["reports"] = -3;
  EXPECT_NE(error(j, 2, 50).find("negative"), std::string::npos);
}

struct SensorRestartMission : ::testing::Test {
  void SetUp() override {
    clean = mission::RunInProcess(f.setup, f.sc.ipast);
    ASSERT_EQ(clean.outcome, "arrived");
    ASSERT_FALSE(clean.reconfigs.empty());
    ASSERT_TRUE(clean.sensor_restarts.empty());
  }
  Fixture f;
  IpastMissionResult clean;
};

TEST_F(SensorRestartMission, KilledSensorsResumeAndTheMissionIsUnchanged) {
  // Kills: the first tick, where the first reconfiguration is issued and where it is done,
  // consecutive ticks, twice the same sensor, and the arrival tick.
  const ReconfigRecord& rc = clean.reconfigs[0];
  const std::vector<std::pair<int, int>> kills = {
      {0, 1}, {1, rc.tick}, {0, rc.done_tick}, {1, 150}, {1, 151}, {0, clean.arrival_tick}};
  IpastSetup setup = f.setup;
  for (const auto& [id, tick] : kills) setup.faults.push_back(SensorKill(id, tick));
  setup.sensor_restarts = 3;
  const IpastMissionResult r = mission::RunInProcess(setup, f.sc.ipast);
  ExpectSameMission(clean, r);
  EXPECT_TRUE(r.membership.empty());
  // Each kill is a restart, taken at the kill tick, with the sensor's next incarnation.
  ASSERT_EQ(r.sensor_restarts.size(), kills.size());
  std::map<int, int> incarnation;
  for (std::size_t i = 0; i < kills.size(); ++i) {
    EXPECT_EQ(r.sensor_restarts[i].sensor_id, kills[i].first) << i;
    EXPECT_EQ(r.sensor_restarts[i].tick, kills[i].second) << i;
    EXPECT_EQ(r.sensor_restarts[i].incarnation, ++incarnation[kills[i].first]) << i;
  }
}

TEST_F(SensorRestartMission, WithoutARestartLeftAKilledSensorIsLost) {
  IpastSetup setup = f.setup;
  setup.faults = {SensorKill(1, 100), SensorKill(1, 200)};
  setup.sensor_restarts = 1;  // the second kill is for good
  const IpastMissionResult r = mission::RunInProcess(setup, f.sc.ipast);
  ASSERT_EQ(r.sensor_restarts.size(), 1u);
  EXPECT_EQ(r.sensor_restarts[0].tick, 100);
  ASSERT_EQ(r.membership.size(), 1u);
  EXPECT_EQ(r.membership[0].sensor_id, 1);
  EXPECT_EQ(r.membership[0].tick, 200);
  EXPECT_FALSE(r.membership[0].alive);
  // The same as the mission whose only fault is the second kill, without restarts.
  IpastSetup gone = f.setup;
  gone.faults = {SensorKill(1, 200)};
  const IpastMissionResult g = mission::RunInProcess(gone, f.sc.ipast);
  EXPECT_EQ(Bits(g.incurred_cost), Bits(r.incurred_cost));
  ExpectSamePlans(g.plans, r.plans);
  ExpectSameMembership(g.membership, r.membership);
}

TEST_F(SensorRestartMission, ASensorAndTheActorKilledAtOneTickBothResume) {
  IpastSetup setup = f.setup;
  setup.faults = {SensorKill(0, 120), ActorKill(120), ActorKill(180), SensorKill(1, 181)};
  setup.sensor_restarts = 1;
  const IpastMissionResult r = mission::RunInProcess(setup, f.sc.ipast);
  ExpectSameMission(clean, r);
  EXPECT_EQ(r.actor_restarts.size(), 2u);
  // The restarted actor replays its journal, incarnations included: both restarts listed once.
  ASSERT_EQ(r.sensor_restarts.size(), 2u);
  EXPECT_EQ(r.sensor_restarts[0].sensor_id, 0);
  EXPECT_EQ(r.sensor_restarts[1].sensor_id, 1);
  EXPECT_EQ(r.sensor_restarts[1].tick, 181);
}

}  // namespace
}  // namespace ipas
