// Exactly-once delivery of reports to the actor: the report ledger (each sensor's reports
// taken once, in the order of their sequence numbers), ValidateReport's refusal of a negative
// sequence number, the duplicate reason's name and count, and the sensor nodes' numbering of
// their reports.
#include "actor_journal_support.h"

namespace ipas {
namespace {

using namespace test_support;

TEST(ReportLedger, TakesEachSensorsReportsOnceInOrder) {
  ReportLedger ledger(3);
  EXPECT_EQ(ledger.last_seq(), (std::vector<int>{-1, -1, -1}));
  EXPECT_EQ(ledger.taken(), 0u);
  // Fresh seqs in order are taken.
  for (int seq = 0; seq < 4; ++seq) {
    const SensorReport r = MakeReport(0, seq);
    ASSERT_EQ(ledger.Check(r), Reject::kOk) << seq;
    ledger.Take(r);
    EXPECT_EQ(ledger.last(0), seq);
    // The same report again, and every older one, is a duplicate.
    for (int old = 0; old <= seq; ++old)
      EXPECT_EQ(ledger.Check(MakeReport(0, old)), Reject::kDuplicate) << old << " after " << seq;
  }
  EXPECT_EQ(ledger.taken(), 4u);
  // A gap (reports lost on the way) is not a duplicate: the next report above the last is taken.
  ASSERT_EQ(ledger.Check(MakeReport(0, 9)), Reject::kOk);
  ledger.Take(MakeReport(0, 9));
  EXPECT_EQ(ledger.Check(MakeReport(0, 5)), Reject::kDuplicate);  // below the last, never seen
  EXPECT_EQ(ledger.Check(MakeReport(0, 10)), Reject::kOk);
  // Per sensor: sensor 0's numbers do not affect sensors 1 and 2.
  EXPECT_EQ(ledger.last(1), -1);
  EXPECT_EQ(ledger.Check(MakeReport(1, 0)), Reject::kOk);
  ledger.Take(MakeReport(1, 0));
  EXPECT_EQ(ledger.Check(MakeReport(1, 0)), Reject::kDuplicate);
  EXPECT_EQ(ledger.Check(MakeReport(2, 0)), Reject::kOk);
  EXPECT_EQ(ledger.Check(MakeReport(0, 9)), Reject::kDuplicate);
  EXPECT_EQ(ledger.last_seq(), (std::vector<int>{9, 0, -1}));
  EXPECT_EQ(ledger.taken(), 6u);
  EXPECT_EQ(ledger.measurements_taken(), 0u);  // none of these carried a measurement
  SensorReport m = MakeReport(2, 0);
  m.has_measurement = true;
  m.state = SensorState::kMeasuring;
  m.z = 1.5;
  ledger.Take(m);
  EXPECT_EQ(ledger.taken(), 7u);
  EXPECT_EQ(ledger.measurements_taken(), 1u);
  // The tick plays no part: only (sensor, seq).
  EXPECT_EQ(ledger.Check(MakeReport(1, 0, 500)), Reject::kDuplicate);
  EXPECT_EQ(ledger.Check(MakeReport(1, 1, 0)), Reject::kOk);
}

TEST(ReportLedger, UnknownSensorsAreRefused) {
  ReportLedger ledger(2);
  EXPECT_EQ(ledger.Check(MakeReport(-1, 0)), Reject::kUnknownSensor);
  EXPECT_EQ(ledger.Check(MakeReport(2, 0)), Reject::kUnknownSensor);
  EXPECT_EQ(ledger.Check(MakeReport(INT_MAX, 0)), Reject::kUnknownSensor);
  EXPECT_EQ(ledger.Check(MakeReport(1, 0)), Reject::kOk);
  ReportLedger none;  // no sensors at all
  EXPECT_EQ(none.Check(MakeReport(0, 0)), Reject::kUnknownSensor);
  EXPECT_EQ(ledger.taken(), 0u);
}

TEST(ReportLedgerDeathTest, TakingADuplicateIsAnInternalError) {
  ReportLedger ledger(1);
  ledger.Take(MakeReport(0, 3));
  EXPECT_DEATH(ledger.Take(MakeReport(0, 3)), "internal invariant failed");
}

TEST(ReportLedger, ValidateReportRefusesANegativeSeq) {
  ValidationLimits lim;
  lim.n_s = 2;
  lim.n_r = 20;
  lim.n_p = 9;
  lim.min_tick = 0;
  lim.max_tick = 100;
  SensorReport r = MakeReport(1, 0, 5);
  r.vertex = 21;
  EXPECT_EQ(ValidateReport(r, lim), Reject::kOk);
  r.seq = INT_MAX;
  EXPECT_EQ(ValidateReport(r, lim), Reject::kOk);
  r.seq = -1;
  EXPECT_EQ(ValidateReport(r, lim), Reject::kBadIndex);
  r.seq = INT_MIN;
  EXPECT_EQ(ValidateReport(r, lim), Reject::kBadIndex);
  // An unknown sensor is reported first (the id decides whose numbers seq would be).
  r.sensor_id = 2;
  EXPECT_EQ(ValidateReport(r, lim), Reject::kUnknownSensor);
}

TEST(ReportLedger, DuplicateIsANamedCountedReason) {
  EXPECT_STREQ(RejectName(Reject::kDuplicate), "duplicate");
  const std::vector<Reject>& all = AllRejects();
  EXPECT_NE(std::find(all.begin(), all.end(), Reject::kDuplicate), all.end());
  EXPECT_EQ(std::find(all.begin(), all.end(), Reject::kOk), all.end());
  EXPECT_EQ(all.size(), static_cast<std::size_t>(Reject::kOldIncarnation));
  std::set<std::string> names;
  for (Reject r : all) names.insert(RejectName(r));
  EXPECT_EQ(names.size(), all.size());  // every reason its own name
  RejectCounter c;
  EXPECT_FALSE(c.Admit(Reject::kDuplicate));
  EXPECT_FALSE(c.Admit(Reject::kDuplicate));
  EXPECT_EQ(c.count(Reject::kDuplicate), 2u);
  EXPECT_EQ(c.Summary(), "duplicate=2");
}

TEST(ActorJournal, SensorNodesNumberTheirReportsFromZero) {
  // Two sensors measuring every 2 ticks; one is sent away mid-way (moving, then measuring), the
  // other stood down: every report, measuring or not, takes the next number of its own sensor.
  SensorNode a(0, 5, 1, 0.1, 2, 7), b(1, 9, 2, 0.1, 2, 7);
  std::vector<int> seq_a, seq_b;
  for (int tick = 0; tick < 12; ++tick) {
    if (tick == 3) {
      SensorCommand go;
      go.sensor_id = 0;
      go.target_vertex = 40;
      go.assigned_basis = 3;
      go.issued_tick = 3;
      go.arrive_tick = 7;
      a.OnCommand(go);
      SensorCommand down;
      down.sensor_id = 1;
      down.target_vertex = kStandDown;
      down.issued_tick = 3;
      down.arrive_tick = 3;
      b.OnCommand(down);
    }
    const SensorReport ra = a.Report(tick, 2.0);
    seq_a.push_back(ra.seq);
    EXPECT_EQ(ra.sensor_id, 0);
    EXPECT_EQ(ra.tick, tick);
    if (tick % 3 == 0) continue;  // sensor 1 reports on two ticks of three only
    seq_b.push_back(b.Report(tick, 2.0).seq);
  }
  std::vector<int> want_a(12), want_b(seq_b.size());
  for (int i = 0; i < 12; ++i) want_a[static_cast<std::size_t>(i)] = i;
  for (std::size_t i = 0; i < want_b.size(); ++i) want_b[i] = static_cast<int>(i);
  EXPECT_EQ(seq_a, want_a);
  EXPECT_EQ(seq_b, want_b);
  EXPECT_EQ(seq_b.size(), 8u);
}

}  // namespace
}  // namespace ipas
