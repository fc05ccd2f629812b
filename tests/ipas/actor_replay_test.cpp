// The journal replay: a fresh actor fed the journaled ticks ends in the journaled state (plans,
// reconfigurations, membership, ledger), through the files too, and a journal that does not
// reproduce (an altered measurement or digest, a tick missing or twice, a duplicate report) is
// named at its first bad tick.
#include "mission/inproc_engine.h"
#include "actor_journal_support.h"

namespace ipas {
namespace {

using namespace test_support;

TEST(ActorJournal, ReplayRebuildsTheActorAndItsLedger) {
  Fixture f;
  // A sensor lost on the way, so the journal carries membership changes too.
  const int n = 160;
  const Driven d = Drive(f, n, 1, 120);
  ASSERT_EQ(static_cast<int>(d.journal.size()), n);
  ASSERT_GE(d.actor->plans().size(), 2u);
  ASSERT_FALSE(d.actor->membership().empty());
  // The driver is the engine: its plans are the engine's with the same sensor kill.
  IpastSetup setup = f.setup;
  setup.faults = {SensorKill(1, 120)};
  const IpastMissionResult engine = mission::RunInProcess(setup, f.sc.ipast);
  ASSERT_GE(engine.plans.size(), d.actor->plans().size());
  ExpectSamePlans(std::vector<PlanRecord>(engine.plans.begin(),
                                          engine.plans.begin() + static_cast<long>(d.actor->plans().size())),
                  d.actor->plans());
  // Every sensor reports every tick: its seq is the tick.
  for (const JournalTick& t : d.journal)
    for (const SensorReport& r : t.reports) ASSERT_EQ(r.seq, r.tick);

  ActorNode fresh(*f.problem, f.setup.dynamics, f.sc.ipast, d.s0, d.b0);
  ReportLedger ledger(f.sc.ipast.n_s);
  std::vector<int> seen;
  ActorStep last;
  const std::string why = ReplayJournal(
      d.journal, &fresh, &ledger,
      [&](const JournalTick& t, const ActorStep& step) {
        seen.push_back(t.tick);
        ExpectSameCommands(d.steps[static_cast<std::size_t>(t.tick)].commands, step.commands,
                           "tick " + std::to_string(t.tick));
      },
      &last);
  EXPECT_EQ(why, "");
  ASSERT_EQ(seen.size(), static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) EXPECT_EQ(seen[static_cast<std::size_t>(i)], i);
  EXPECT_EQ(CompareCheckpoints(d.last, SnapshotActor(fresh, n - 1, last, ledger)), "");
  ExpectSamePlans(d.actor->plans(), fresh.plans());
  ExpectSameReconfigs(d.actor->reconfigs(), fresh.reconfigs());
  ExpectSameMembership(d.actor->membership(), fresh.membership());
  EXPECT_EQ(fresh.measurements_applied(), d.actor->measurements_applied());
  // The ledger: every journaled report taken once; redelivering any of them is a duplicate.
  std::uint64_t reports = 0;
  for (const JournalTick& t : d.journal) reports += t.reports.size();
  EXPECT_EQ(ledger.taken(), reports);
  std::uint64_t measured = 0;
  for (const JournalTick& t : d.journal)
    for (const SensorReport& r : t.reports) measured += r.has_measurement ? 1 : 0;
  EXPECT_EQ(ledger.measurements_taken(), measured);
  EXPECT_GT(measured, 0u);
  EXPECT_LT(measured, reports);
  EXPECT_EQ(ledger.last_seq(), d.ledger->last_seq());
  EXPECT_EQ(ledger.last(0), n - 1);
  EXPECT_EQ(ledger.last(1), 119);
  for (const JournalTick& t : d.journal)
    for (const SensorReport& r : t.reports) EXPECT_EQ(ledger.Check(r), Reject::kDuplicate);
  // The restored actor's next report is taken.
  EXPECT_EQ(ledger.Check(MakeReport(0, n, n)), Reject::kOk);
}

TEST(ActorJournal, ReplayRestoresASensorThatCameBack) {
  // Sensor 0 is lost at tick 30 and back at tick 90: the journal carries both changes.
  Fixture f;
  const Driven d = Drive(f, 130, 0, 30, 90);
  ASSERT_EQ(d.actor->membership().size(), 2u);
  EXPECT_FALSE(d.actor->membership()[0].alive);
  EXPECT_EQ(d.actor->membership()[1].tick, 90);
  EXPECT_TRUE(d.actor->membership()[1].alive);
  EXPECT_TRUE(d.actor->sensor_alive(0));
  // The sensor numbers on from where it stopped: its report of tick 90 is its 31st.
  EXPECT_EQ(d.journal[90].reports[0].seq, 30);
  ActorNode fresh(*f.problem, f.setup.dynamics, f.sc.ipast, d.s0, d.b0);
  ReportLedger ledger(f.sc.ipast.n_s);
  ActorStep last;
  EXPECT_EQ(ReplayJournal(d.journal, &fresh, &ledger, nullptr, &last), "");
  EXPECT_TRUE(fresh.sensor_alive(0));
  ExpectSameMembership(d.actor->membership(), fresh.membership());
  EXPECT_EQ(CompareCheckpoints(d.last, SnapshotActor(fresh, 129, last, ledger)), "");
  EXPECT_EQ(ledger.last(0), 129 - 60);
}

TEST(ActorJournal, SnapshotHoldsTheActorsState) {
  // At the first plan's tick (24) the actor issues its first reconfiguration's commands.
  Fixture f;
  const Driven d = Drive(f, 25, 1, 10);
  const ActorStep& step = d.steps.back();
  ASSERT_FALSE(step.commands.empty());
  const ActorCheckpoint c = SnapshotActor(*d.actor, 24, step, *d.ledger);
  EXPECT_EQ(c.tick, 24);
  EXPECT_EQ(c.l, d.actor->l());
  EXPECT_EQ(c.plan_final, d.actor->plan_final());
  EXPECT_EQ(c.plan_fail, d.actor->plan_fail());
  EXPECT_EQ(c.position, d.actor->position());
  EXPECT_EQ(c.n_plans, 1);
  EXPECT_EQ(c.measurements_applied, d.actor->measurements_applied());
  EXPECT_GT(c.measurements_applied, 0);
  EXPECT_EQ(c.dropped_reports, d.actor->dropped_reports());
  EXPECT_TRUE(SameBits(c.theta, d.actor->filter().theta()));
  EXPECT_TRUE(SameBits(c.covariance, d.actor->filter().covariance()));
  ExpectSameCommands(step.commands, c.commands, "commands");
  EXPECT_EQ(c.done, step.done);
  EXPECT_EQ(c.last_seq, (std::vector<int>{24, 9}));
  EXPECT_EQ(c.alive, (std::vector<bool>{true, false}));
  EXPECT_EQ(CheckpointDigest(c), d.journal.back().digest);
}

TEST(ActorJournal, ReplayThroughTheFilesRestoresTheState) {
  // What a restarted distributed actor does: read the journal and state files, replay, compare.
  Fixture f;
  const Driven d = Drive(f, 70);
  TempDir tmp;
  JournalHeader h;
  h.scenario = f.sc.name;
  h.seed = f.sc.seed;
  h.n_s = f.sc.ipast.n_s;
  h.n_p = f.problem->basis.size();
  h.final_tick = ToTicks(f.sc.ipast).final_tick;
  ActorJournalFile jf = ActorJournalFile::Create(tmp.path(), h);
  for (const JournalTick& t : d.journal) jf.AppendTick(t);
  jf.WriteState(d.last);
  ActorCheckpoint state;
  const JournalContents c = ActorJournalFile::Read(tmp.path(), h, &state);
  ASSERT_EQ(c.ticks.size(), d.journal.size());
  ActorNode fresh(*f.problem, f.setup.dynamics, f.sc.ipast, d.s0, d.b0);
  ReportLedger ledger(h.n_s);
  ActorStep last;
  EXPECT_EQ(ReplayJournal(c.ticks, &fresh, &ledger, nullptr, &last), "");
  EXPECT_EQ(CompareCheckpoints(state, SnapshotActor(fresh, c.ticks.back().tick, last, ledger)), "");
  ExpectSamePlans(d.actor->plans(), fresh.plans());
}

TEST(ActorJournal, ReplayDetectsAJournalThatDoesNotReproduce) {
  Fixture f;
  const Driven d = Drive(f, 40);
  auto replay = [&](const std::vector<JournalTick>& journal, int* calls) {
    ActorNode fresh(*f.problem, f.setup.dynamics, f.sc.ipast, d.s0, d.b0);
    ReportLedger ledger(f.sc.ipast.n_s);
    *calls = 0;
    return ReplayJournal(journal, &fresh, &ledger,
                         [&](const JournalTick&, const ActorStep&) { ++*calls; }, nullptr);
  };
  int calls = 0;
  ASSERT_EQ(replay(d.journal, &calls), "");
  EXPECT_EQ(calls, 40);

  // One measurement altered (tick 10 is a measuring tick before the first plan): the state
  // after tick 10 is not the journaled one; the ticks before it still replay.
  {
    std::vector<JournalTick> j = d.journal;
    ASSERT_EQ(j[10].tick, 10);
    ASSERT_TRUE(j[10].reports[1].has_measurement);
    j[10].reports[1].z += 1e-6;
    const std::string why = replay(j, &calls);
    EXPECT_EQ(why.rfind("tick 10 does not replay to the state it journaled (digest ", 0), 0u) << why;
    EXPECT_EQ(calls, 10);
  }
  // A journaled digest altered.
  {
    std::vector<JournalTick> j = d.journal;
    j[25].digest ^= 1;
    const std::string why = replay(j, &calls);
    EXPECT_EQ(why.rfind("tick 25 does not replay", 0), 0u) << why;
    EXPECT_EQ(calls, 25);
  }
  // A tick missing.
  {
    std::vector<JournalTick> j = d.journal;
    j.erase(j.begin() + 7);
    EXPECT_EQ(replay(j, &calls), "the journal jumps from tick 6 to 8");
    EXPECT_EQ(calls, 7);
  }
  // Not starting at tick 0.
  {
    std::vector<JournalTick> j(d.journal.begin() + 1, d.journal.end());
    EXPECT_EQ(replay(j, &calls), "the journal jumps from tick -1 to 1");
    EXPECT_EQ(calls, 0);
  }
  // A tick twice.
  {
    std::vector<JournalTick> j = d.journal;
    j.insert(j.begin() + 5, j[4]);
    EXPECT_EQ(replay(j, &calls), "the journal jumps from tick 4 to 4");
  }
  // A report delivered twice: sensor 0's report of tick 12 again at tick 13.
  {
    std::vector<JournalTick> j = d.journal;
    j[13].reports[0].seq = j[12].reports[0].seq;
    EXPECT_EQ(replay(j, &calls), "tick 13: report 12 of sensor 0 is duplicate");
    EXPECT_EQ(calls, 13);
  }
  // The same report twice within a tick.
  {
    std::vector<JournalTick> j = d.journal;
    j[3].reports.push_back(j[3].reports[1]);
    EXPECT_EQ(replay(j, &calls), "tick 3: report 3 of sensor 1 is duplicate");
  }
  // A report of a sensor the mission does not have.
  {
    std::vector<JournalTick> j = d.journal;
    j[2].reports[1].sensor_id = 2;
    EXPECT_EQ(replay(j, &calls), "tick 2: report 2 of sensor 2 is unknown_sensor");
  }
  // A membership change of a sensor the mission does not have.
  {
    std::vector<JournalTick> j = d.journal;
    j[5].changes.push_back({7, false, "x"});
    EXPECT_EQ(replay(j, &calls), "tick 5: a membership change of sensor 7");
    EXPECT_EQ(calls, 5);
  }
  // A membership change the actor never saw changes its state.
  {
    std::vector<JournalTick> j = d.journal;
    j[5].changes.push_back({1, false, kNoReport});
    EXPECT_EQ(replay(j, &calls).rfind("tick 5 does not replay", 0), 0u);
  }
}

}  // namespace
}  // namespace ipas
