// Actor checkpoint and restart (docs/PROTOCOL.md, Faults and actor restarts): the report ledger
// (exactly-once delivery), the checkpoint's JSON form and digest, the journal files, the journal
// replay, and the in-process engine's actor kill + restart, which must leave the mission exactly as
// it was.
#include "mission/inproc_engine.h"
#include "ipas/actor_journal.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "config/scenario.h"
#include "ipast_fixture.h"
#include "ipas/validate.h"

namespace ipas {
namespace {

namespace fs = std::filesystem;

// ---- helpers --------------------------------------------------------------------------------

std::uint64_t Bits(double d) {
  std::uint64_t u = 0;
  std::memcpy(&u, &d, sizeof u);
  return u;
}

// Bit-for-bit equality of two Eigen objects (same shape, same bytes).
template <class A, class B>
bool SameBits(const A& a, const B& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < a.cols(); ++j)
      if (Bits(a(i, j)) != Bits(b(i, j))) return false;
  return true;
}

SensorReport MakeReport(int id, int seq, int tick = 0) {
  SensorReport r;
  r.sensor_id = id;
  r.seq = seq;
  r.tick = tick;
  return r;
}

void ExpectSameReport(const SensorReport& a, const SensorReport& b, const std::string& where) {
  EXPECT_EQ(a.sensor_id, b.sensor_id) << where;
  EXPECT_EQ(a.seq, b.seq) << where;
  EXPECT_EQ(a.tick, b.tick) << where;
  EXPECT_EQ(a.state, b.state) << where;
  EXPECT_EQ(a.vertex, b.vertex) << where;
  EXPECT_EQ(a.assigned_basis, b.assigned_basis) << where;
  EXPECT_EQ(a.has_measurement, b.has_measurement) << where;
  EXPECT_EQ(Bits(a.z), Bits(b.z)) << where << ": z " << a.z << " vs " << b.z;
}

void ExpectSameTick(const JournalTick& a, const JournalTick& b) {
  const std::string w = "tick " + std::to_string(a.tick);
  EXPECT_EQ(a.tick, b.tick);
  EXPECT_EQ(a.digest, b.digest) << w;
  ASSERT_EQ(a.changes.size(), b.changes.size()) << w;
  for (std::size_t i = 0; i < a.changes.size(); ++i) {
    EXPECT_EQ(a.changes[i].sensor_id, b.changes[i].sensor_id) << w;
    EXPECT_EQ(a.changes[i].alive, b.changes[i].alive) << w;
    EXPECT_EQ(a.changes[i].reason, b.changes[i].reason) << w;
  }
  ASSERT_EQ(a.reports.size(), b.reports.size()) << w;
  for (std::size_t i = 0; i < a.reports.size(); ++i)
    ExpectSameReport(a.reports[i], b.reports[i], w + " report " + std::to_string(i));
}

std::string ReadAll(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}
void WriteAll(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
}
std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string l;
  while (std::getline(in, l)) out.push_back(l);
  return out;
}
std::string Join(const std::vector<std::string>& lines) {
  std::string s;
  for (const std::string& l : lines) s += l + "\n";
  return s;
}

// A fresh directory under the system's temporary directory, removed at the end.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = (fs::temp_directory_path() /
             ("ipas_actor_journal_" + std::string(info->name()) + "_" + std::to_string(::getpid())))
                .string();
    fs::remove_all(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// What the message says, or "(no exception)".
template <class F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no exception)";
}

// configs/ipast_illustrative.yaml by default.
struct Fixture : test_support::IpastFixture {
  Fixture() : IpastFixture(File("ipast_illustrative.yaml")) {}
  explicit Fixture(config::Scenario s) : IpastFixture(std::move(s)) {}
};

// Drives an actor tick by tick as the in-process engine does (sensors report on the field's
// tick, the actor takes the reports into its ledger and ticks, commands reach the sensors on the
// next tick), journaling every tick. Sensor `kill_sensor` sends nothing from `kill_tick` on
// (until `back_tick`, where the actor is told it is back and it reports again).
struct Driven {
  std::vector<int> s0, b0;
  std::vector<JournalTick> journal;
  std::vector<ActorStep> steps;
  std::unique_ptr<ActorNode> actor;
  std::unique_ptr<ReportLedger> ledger;
  ActorCheckpoint last;
};

Driven Drive(const Fixture& f, int n_ticks, int kill_sensor = -1, int kill_tick = -1,
             int back_tick = INT_MAX) {
  const StaticProblem& pb = *f.problem;
  const IpastOptions& o = f.sc.ipast;
  const IpastTicks t = ToTicks(o);
  Driven d;
  InitialIpastPlacement(pb, o, &d.s0, &d.b0);
  FieldNode field(pb, f.setup.dynamics, f.setup.theta0, f.setup.seed);
  std::vector<SensorNode> sensors;
  for (int k = 0; k < o.n_s; ++k)
    sensors.emplace_back(k, d.s0[k], d.b0[k], pb.noise_std, t.m, f.setup.seed);
  d.actor = std::make_unique<ActorNode>(pb, f.setup.dynamics, o, d.s0, d.b0);
  d.ledger = std::make_unique<ReportLedger>(o.n_s);
  std::vector<SensorCommand> inbox;
  for (int k = 0; k < n_ticks; ++k) {
    auto gone = [&](int id) { return id == kill_sensor && k >= kill_tick && k < back_tick; };
    for (const SensorCommand& c : inbox)
      if (!gone(c.sensor_id)) sensors[c.sensor_id].OnCommand(c);
    inbox.clear();
    JournalTick e;
    e.tick = k;
    for (SensorNode& s : sensors) {
      if (gone(s.id())) {
        e.changes.push_back({s.id(), false, kNoReport});
        continue;
      }
      if (s.id() == kill_sensor && k == back_tick) e.changes.push_back({s.id(), true, "back"});
      e.reports.push_back(s.Report(k, s.Measures(k) ? field.TrueThreat(s.vertex()) : 0.0));
    }
    for (const MembershipChange& m : e.changes) {
      if (m.alive) {
        d.actor->SensorBack(m.sensor_id, k, m.reason);
      } else {
        d.actor->SensorLost(m.sensor_id, k, m.reason);
      }
    }
    for (const SensorReport& r : e.reports) {
      EXPECT_EQ(d.ledger->Check(r), Reject::kOk);
      d.ledger->Take(r);
    }
    ActorStep step = d.actor->Tick(k, e.reports);
    d.last = SnapshotActor(*d.actor, k, step, *d.ledger);
    e.digest = CheckpointDigest(d.last);
    d.journal.push_back(e);
    inbox = step.commands;
    d.steps.push_back(std::move(step));
    if (d.steps.back().done) break;
    field.Advance();
  }
  return d;
}

void ExpectSamePlans(const std::vector<PlanRecord>& a, const std::vector<PlanRecord>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string w = "plan " + std::to_string(i + 1);
    EXPECT_EQ(a[i].index, b[i].index) << w;
    EXPECT_EQ(a[i].l, b[i].l) << w;
    EXPECT_EQ(a[i].start_tick, b[i].start_tick) << w;
    EXPECT_EQ(a[i].ready_tick, b[i].ready_tick) << w;
    EXPECT_EQ(a[i].status, b[i].status) << w;
    EXPECT_EQ(a[i].vertices, b[i].vertices) << w;
    EXPECT_EQ(Bits(a[i].estimated_cost), Bits(b[i].estimated_cost)) << w;
    EXPECT_EQ(Bits(a[i].variance), Bits(b[i].variance)) << w;
    EXPECT_EQ(Bits(a[i].eps1), Bits(b[i].eps1)) << w;
    EXPECT_EQ(a[i].accepted, b[i].accepted) << w;
    EXPECT_TRUE(SameBits(a[i].theta_hat, b[i].theta_hat)) << w;
    EXPECT_EQ(a[i].has_prop2, b[i].has_prop2) << w;
    EXPECT_EQ(Bits(a[i].prop2_reconfig), Bits(b[i].prop2_reconfig)) << w;
    EXPECT_EQ(Bits(a[i].prop2_collect), Bits(b[i].prop2_collect)) << w;
    EXPECT_EQ(Bits(a[i].prop2_plan), Bits(b[i].prop2_plan)) << w;
    EXPECT_EQ(a[i].waits, b[i].waits) << w;
    EXPECT_EQ(a[i].expanded, b[i].expanded) << w;
    // (wall_ms is real time and differs between runs.)
  }
}

void ExpectSameCommands(const std::vector<SensorCommand>& a, const std::vector<SensorCommand>& b,
                        const std::string& w) {
  ASSERT_EQ(a.size(), b.size()) << w;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].sensor_id, b[i].sensor_id) << w;
    EXPECT_EQ(a[i].target_vertex, b[i].target_vertex) << w;
    EXPECT_EQ(a[i].assigned_basis, b[i].assigned_basis) << w;
    EXPECT_EQ(a[i].arrive_tick, b[i].arrive_tick) << w;
    EXPECT_EQ(a[i].issued_tick, b[i].issued_tick) << w;
  }
}

void ExpectSameReconfigs(const std::vector<ReconfigRecord>& a, const std::vector<ReconfigRecord>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string w = "reconfiguration " + std::to_string(i);
    EXPECT_EQ(a[i].tick, b[i].tick) << w;
    EXPECT_EQ(a[i].done_tick, b[i].done_tick) << w;
    EXPECT_EQ(a[i].cover, b[i].cover) << w;
    EXPECT_EQ(a[i].bases, b[i].bases) << w;
    ASSERT_EQ(a[i].influence.size(), b[i].influence.size()) << w;
    for (std::size_t j = 0; j < a[i].influence.size(); ++j)
      EXPECT_EQ(Bits(a[i].influence[j]), Bits(b[i].influence[j])) << w;
    ExpectSameCommands(a[i].commands, b[i].commands, w);
  }
}

void ExpectSameMembership(const std::vector<MembershipEvent>& a, const std::vector<MembershipEvent>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].tick, b[i].tick);
    EXPECT_EQ(a[i].sensor_id, b[i].sensor_id);
    EXPECT_EQ(a[i].alive, b[i].alive);
    EXPECT_EQ(a[i].reason, b[i].reason);
  }
}

// Everything the actor decides or the referee scores, bit for bit.
void ExpectSameMission(const IpastMissionResult& want, const IpastMissionResult& got) {
  EXPECT_EQ(want.outcome, got.outcome);
  EXPECT_EQ(want.final_tick, got.final_tick);
  EXPECT_EQ(want.arrival_tick, got.arrival_tick);
  EXPECT_EQ(want.measurements_applied, got.measurements_applied);
  EXPECT_EQ(want.dropped_reports, got.dropped_reports);
  EXPECT_EQ(want.initial_sensors, got.initial_sensors);
  EXPECT_EQ(want.initial_bases, got.initial_bases);
  ExpectSamePlans(want.plans, got.plans);
  ExpectSameReconfigs(want.reconfigs, got.reconfigs);
  ExpectSameMembership(want.membership, got.membership);
  ASSERT_EQ(want.timeline.size(), got.timeline.size());
  for (std::size_t i = 0; i < want.timeline.size(); ++i) {
    const IpastTimelinePoint &a = want.timeline[i], &b = got.timeline[i];
    EXPECT_EQ(a.tick, b.tick);
    EXPECT_EQ(Bits(a.var_current), Bits(b.var_current)) << "tick " << a.tick;
    EXPECT_EQ(Bits(a.eps1_current), Bits(b.eps1_current)) << "tick " << a.tick;
  }
  ASSERT_EQ(want.estimation.size(), got.estimation.size());
  for (std::size_t i = 0; i < want.estimation.size(); ++i) {
    EXPECT_EQ(Bits(want.estimation[i].rmse), Bits(got.estimation[i].rmse)) << "tick " << i;
    EXPECT_EQ(Bits(want.estimation[i].nees), Bits(got.estimation[i].nees)) << "tick " << i;
  }
  EXPECT_EQ(Bits(want.incurred_cost), Bits(got.incurred_cost));
  EXPECT_EQ(want.plan_true_cost.size(), got.plan_true_cost.size());
}

SensorFault ActorKill(int tick) {
  SensorFault f;
  f.process = "actor";
  f.sensor_id = -1;
  f.tick = tick;
  f.kind = "kill";
  return f;
}
SensorFault SensorKill(int id, int tick) {
  SensorFault f;
  f.sensor_id = id;
  f.tick = tick;
  return f;
}

// ---- 1. ReportLedger, ValidateReport's seq, the reject's name --------------------------------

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
  EXPECT_EQ(all.size(), static_cast<std::size_t>(Reject::kDuplicate));
  std::set<std::string> names;
  for (Reject r : all) names.insert(RejectName(r));
  EXPECT_EQ(names.size(), all.size());  // every reason its own name
  RejectCounter c;
  EXPECT_FALSE(c.Admit(Reject::kDuplicate));
  EXPECT_FALSE(c.Admit(Reject::kDuplicate));
  EXPECT_EQ(c.count(Reject::kDuplicate), 2u);
  EXPECT_EQ(c.Summary(), "duplicate=2");
}

// ---- 2. SensorNode numbers its reports --------------------------------------------------------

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

// ---- 3. Checkpoint JSON, digest, comparison ---------------------------------------------------

ActorCheckpoint AwkwardCheckpoint() {
  ActorCheckpoint c;
  c.tick = 321;
  c.l = 4;
  c.plan_final = true;
  c.plan_fail = false;
  c.position = 57;
  c.n_plans = 3;
  c.measurements_applied = 612;
  c.dropped_reports = 2;
  c.done = false;
  c.theta.resize(7);
  c.theta << 0.1 + 0.2, 1e-300, -0.0, std::numeric_limits<double>::denorm_min(),
      std::numeric_limits<double>::max(), -1.0 / 3.0, 6.02214076e23;
  c.covariance.resize(3, 3);
  c.covariance << 1.0 / 3.0, 0.1 + 0.2, -1e-300,  //
      0.30000000000000004, 2.0 / 3.0, std::nextafter(1.0, 2.0),  //
      -0.0, 5e-324, 1e308;
  SensorCommand m;
  m.sensor_id = 1;
  m.target_vertex = 210;
  m.assigned_basis = 4;
  m.arrive_tick = 400;
  m.issued_tick = 360;
  c.commands.push_back(m);
  m.sensor_id = 0;
  m.target_vertex = kStandDown;
  m.assigned_basis = -1;
  c.commands.push_back(m);
  c.last_seq = {320, -1, 17};
  c.alive = {true, false, true};
  return c;
}

void ExpectSameCheckpoint(const ActorCheckpoint& a, const ActorCheckpoint& b) {
  EXPECT_EQ(a.tick, b.tick);
  EXPECT_EQ(a.l, b.l);
  EXPECT_EQ(a.plan_final, b.plan_final);
  EXPECT_EQ(a.plan_fail, b.plan_fail);
  EXPECT_EQ(a.position, b.position);
  EXPECT_EQ(a.n_plans, b.n_plans);
  EXPECT_EQ(a.measurements_applied, b.measurements_applied);
  EXPECT_EQ(a.dropped_reports, b.dropped_reports);
  EXPECT_EQ(a.done, b.done);
  EXPECT_TRUE(SameBits(a.theta, b.theta));
  EXPECT_TRUE(SameBits(a.covariance, b.covariance));
  ExpectSameCommands(a.commands, b.commands, "commands");
  EXPECT_EQ(a.last_seq, b.last_seq);
  EXPECT_EQ(a.alive, b.alive);
}

TEST(ActorJournal, CheckpointJsonRoundTripIsBitExact) {
  const ActorCheckpoint c = AwkwardCheckpoint();
  // Through text, as the state file holds it.
  const std::string text = CheckpointToJson(c).dump();
  const ActorCheckpoint back = CheckpointFromJson(nlohmann::json::parse(text));
  ExpectSameCheckpoint(c, back);
  EXPECT_TRUE(std::signbit(back.theta(2)));        // -0.0 keeps its sign
  EXPECT_TRUE(std::signbit(back.covariance(2, 0)));
  EXPECT_EQ(back.theta(3), std::numeric_limits<double>::denorm_min());
  EXPECT_EQ(back.covariance(0, 1), 0.30000000000000004);
  // The JSON holds the covariance row by row: (0, 1) and (1, 0) are not mixed up.
  EXPECT_EQ(Bits(back.covariance(1, 2)), Bits(std::nextafter(1.0, 2.0)));
  EXPECT_EQ(Bits(back.covariance(0, 2)), Bits(-1e-300));
  EXPECT_EQ(CompareCheckpoints(c, back), "");
  EXPECT_EQ(CheckpointDigest(c), CheckpointDigest(back));
  // And a second round gives the same document.
  EXPECT_EQ(CheckpointToJson(back).dump(), text);
}

TEST(ActorJournal, DigestIsOfTheBitsSoMinusZeroIsNotZero) {
  // The digest and CompareCheckpoints are both bit for bit: -0.0 and 0.0 are different states
  // (they are equal numbers, but a replay that flips a sign bit did not reproduce the state).
  ActorCheckpoint plus = AwkwardCheckpoint(), minus = AwkwardCheckpoint();
  plus.theta(2) = 0.0;
  ASSERT_TRUE(std::signbit(minus.theta(2)));
  EXPECT_NE(CheckpointDigest(plus), CheckpointDigest(minus));
  EXPECT_EQ(CompareCheckpoints(plus, minus), "the estimate differs");
  // Each survives the JSON round trip with its own sign (so its own digest checks).
  for (const ActorCheckpoint* c : {&plus, &minus}) {
    const ActorCheckpoint back = CheckpointFromJson(nlohmann::json::parse(CheckpointToJson(*c).dump()));
    EXPECT_EQ(std::signbit(back.theta(2)), std::signbit(c->theta(2)));
    EXPECT_EQ(CheckpointDigest(back), CheckpointDigest(*c));
  }
  // Deterministic, and the sensors' numbers are part of it.
  ActorCheckpoint a, b;
  EXPECT_EQ(CheckpointDigest(a), CheckpointDigest(b));
  b.last_seq = {0};
  EXPECT_NE(CheckpointDigest(a), CheckpointDigest(b));
}

TEST(ActorJournal, CheckpointOfARealActorRoundTrips) {
  Fixture f;
  const Driven d = Drive(f, 90);  // past the first plan (tick 24) and its reconfiguration
  ASSERT_GE(d.last.n_plans, 1);
  ASSERT_EQ(d.last.theta.size(), f.problem->basis.size());
  const ActorCheckpoint back =
      CheckpointFromJson(nlohmann::json::parse(CheckpointToJson(d.last).dump()));
  ExpectSameCheckpoint(d.last, back);
  EXPECT_EQ(CompareCheckpoints(d.last, back), "");
}

TEST(ActorJournal, TamperedCheckpointsAreRefused) {
  const ActorCheckpoint c = AwkwardCheckpoint();
  const nlohmann::json good = CheckpointToJson(c);
  ASSERT_NO_THROW(CheckpointFromJson(good));
  using Edit = void (*)(nlohmann::json&);
  const std::pair<const char*, Edit> edits[] = {
      {"covariance entry", [](nlohmann::json& j) { j["covariance"][1][0] = 0.3; }},
      {"covariance sign", [](nlohmann::json& j) { j["covariance"][2][0] = 0.0; }},
      {"theta one ulp",
       [](nlohmann::json& j) { j["theta_hat"][0] = std::nextafter(0.1 + 0.2, 1.0); }},
      {"tick", [](nlohmann::json& j) { j["tick"] = 322; }},
      {"iteration", [](nlohmann::json& j) { j["l"] = 5; }},
      {"plan_final", [](nlohmann::json& j) { j["plan_final"] = false; }},
      {"done", [](nlohmann::json& j) { j["done"] = true; }},
      {"position", [](nlohmann::json& j) { j["position"] = 58; }},
      {"plans", [](nlohmann::json& j) { j["plans"] = 2; }},
      {"measurements", [](nlohmann::json& j) { j["measurements_applied"] = 611; }},
      {"dropped", [](nlohmann::json& j) { j["dropped_reports"] = 0; }},
      {"command", [](nlohmann::json& j) { j["pending_commands"][0][3] = 401; }},
      {"command gone", [](nlohmann::json& j) { j["pending_commands"].erase(1); }},
      {"last seq", [](nlohmann::json& j) { j["last_report_seq"][2] = 16; }},
      {"alive", [](nlohmann::json& j) { j["alive"][1] = 1; }},
      {"digest", [](nlohmann::json& j) { j["digest"] = "0123456789abcdef"; }},
  };
  for (const auto& [what, edit] : edits) {
    nlohmann::json j = good;
    edit(j);
    const std::string e = ErrorOf([&] { CheckpointFromJson(j); });
    EXPECT_NE(e.find("digest does not match"), std::string::npos) << what << ": " << e;
  }
  // Malformed documents: named, as runtime_error.
  const std::pair<const char*, Edit> malformed[] = {
      {"no theta", [](nlohmann::json& j) { j.erase("theta_hat"); }},
      {"tick text", [](nlohmann::json& j) { j["tick"] = "321"; }},
      {"digest not hex", [](nlohmann::json& j) { j["digest"] = "xyz"; }},
      {"digest upper case", [](nlohmann::json& j) {
         std::string d = j["digest"].get<std::string>();
         std::transform(d.begin(), d.end(), d.begin(), ::toupper);
         if (d == j["digest"].get<std::string>()) d = "X" + d.substr(1);
         j["digest"] = d;
       }},
      {"short covariance row", [](nlohmann::json& j) { j["covariance"][1].erase(2); }},
      {"covariance null", [](nlohmann::json& j) { j["covariance"][0][0] = nullptr; }},
  };
  for (const auto& [what, edit] : malformed) {
    nlohmann::json j = good;
    edit(j);
    EXPECT_THROW(CheckpointFromJson(j), std::runtime_error) << what;
  }
  EXPECT_NE(ErrorOf([&] {
              nlohmann::json j = good;
              j["covariance"][1].erase(2);
              CheckpointFromJson(j);
            }).find("covariance row 1 has 2 entries, not 3"),
            std::string::npos);
}

TEST(ActorJournal, CompareCheckpointsNamesTheFirstDifference) {
  const ActorCheckpoint want = AwkwardCheckpoint();
  EXPECT_EQ(CompareCheckpoints(want, want), "");
  using Edit = void (*)(ActorCheckpoint&);
  struct Case {
    const char* expect;
    Edit edit;
  };
  const Case cases[] = {
      {"tick 322, checkpoint 321", [](ActorCheckpoint& c) { c.tick = 322; }},
      {"iteration l 3, checkpoint 4", [](ActorCheckpoint& c) { c.l = 3; }},
      {"plan_final 0, checkpoint 1", [](ActorCheckpoint& c) { c.plan_final = false; }},
      {"plan_fail 1, checkpoint 0", [](ActorCheckpoint& c) { c.plan_fail = true; }},
      {"position 0, checkpoint 57", [](ActorCheckpoint& c) { c.position = 0; }},
      {"plans 4, checkpoint 3", [](ActorCheckpoint& c) { c.n_plans = 4; }},
      {"measurements applied 610, checkpoint 612",
       [](ActorCheckpoint& c) { c.measurements_applied = 610; }},
      {"dropped reports 3, checkpoint 2", [](ActorCheckpoint& c) { c.dropped_reports = 3; }},
      {"done 1, checkpoint 0", [](ActorCheckpoint& c) { c.done = true; }},
      {"commands 1, checkpoint 2", [](ActorCheckpoint& c) { c.commands.pop_back(); }},
      {"the estimate differs", [](ActorCheckpoint& c) { c.theta(6) = std::nextafter(c.theta(6), 0.0); }},
      {"the estimate differs", [](ActorCheckpoint& c) { c.theta.conservativeResize(6); }},
      {"the covariance differs", [](ActorCheckpoint& c) { c.covariance(2, 2) = 1e307; }},
      {"the covariance differs", [](ActorCheckpoint& c) { c.covariance(0, 0) = -c.covariance(0, 0); }},
      // Same 9 numbers, another shape.
      {"the covariance differs", [](ActorCheckpoint& c) { c.covariance.resize(1, 9); c.covariance.setZero(); }},
      {"command 1 differs", [](ActorCheckpoint& c) { c.commands[1].issued_tick = 361; }},
      {"command 0 differs", [](ActorCheckpoint& c) { c.commands[0].target_vertex = 211; }},
      {"the sensors' last report numbers differ", [](ActorCheckpoint& c) { c.last_seq[0] = 319; }},
      {"the sensors' last report numbers differ", [](ActorCheckpoint& c) { c.last_seq.push_back(0); }},
      {"the membership differs", [](ActorCheckpoint& c) { c.alive[1] = true; }},
      // Several differences: the first in the order above.
      {"iteration l 9, checkpoint 4",
       [](ActorCheckpoint& c) { c.l = 9; c.alive[0] = false; c.theta(0) = 1.0; }},
      {"the estimate differs", [](ActorCheckpoint& c) { c.theta(0) = 1.0; c.last_seq[0] = 0; }},
      {"command 0 differs",
       [](ActorCheckpoint& c) { c.commands[0].sensor_id = 0; c.alive[0] = false; }},
  };
  for (const Case& k : cases) {
    ActorCheckpoint got = want;
    k.edit(got);
    EXPECT_EQ(CompareCheckpoints(want, got), k.expect);
    // A state CompareCheckpoints tells apart, the digest tells apart (equal shape assumed).
    if (got.covariance.rows() == want.covariance.rows() && got.theta.size() == want.theta.size()) {
      EXPECT_NE(CheckpointDigest(want), CheckpointDigest(got)) << k.expect;
    }
  }
}

// ---- 4. The journal files ----------------------------------------------------------------------

JournalHeader Header() {
  JournalHeader h;
  h.scenario = "ipast_illustrative";
  h.seed = 0x8000000000000005ULL;  // beyond int64
  h.n_s = 3;
  h.n_p = 9;
  h.final_tick = 800;
  return h;
}

std::vector<JournalTick> SampleTicks() {
  std::vector<JournalTick> ticks;
  const double zs[] = {0.1 + 0.2, 1e-300, 5e-324, -1.7976931348623157e308, 1.0 / 3.0, 4.0};
  for (int t = 0; t < 4; ++t) {
    JournalTick j;
    j.tick = t;
    for (int id = 0; id < 3; ++id) {
      if (t >= 2 && id == 2) continue;  // sensor 2 lost at tick 2
      SensorReport r = MakeReport(id, t, t);
      r.vertex = 20 * id + t;
      r.assigned_basis = id == 1 ? -1 : id + 3;
      r.state = t == 1 ? SensorState::kMoving : SensorState::kMeasuring;
      r.has_measurement = t != 1;
      r.z = r.has_measurement ? zs[(t + id) % 6] : 0.0;
      j.reports.push_back(r);
    }
    if (t == 2) j.changes.push_back({2, false, kNoReport});
    if (t == 3) j.changes.push_back({0, true, "a \"current\" report\nagain, \xc3\xa9"});
    j.digest = t == 0 ? 0 : (t == 1 ? ~0ULL : 0x0123456789abcdefULL * static_cast<unsigned>(t));
    ticks.push_back(j);
  }
  return ticks;
}

TEST(ActorJournalFile, WhatIsWrittenIsReadBackBitForBit) {
  TempDir tmp;
  const std::string dir = tmp.path() + "/nested/checkpoint";  // Create makes the directories
  ActorJournalFile jf = ActorJournalFile::Create(dir, Header());
  EXPECT_EQ(jf.dir(), dir);
  const std::vector<JournalTick> ticks = SampleTicks();
  jf.AppendTick(ticks[0]);
  jf.AppendTick(ticks[1]);
  jf.AppendFault({2, "kill"});
  jf.AppendTick(ticks[2]);
  jf.AppendTick(ticks[3]);
  jf.AppendFault({4, "stop"});
  const ActorCheckpoint state = AwkwardCheckpoint();
  jf.WriteState(AwkwardCheckpoint());
  EXPECT_FALSE(fs::exists(dir + "/state.json.tmp"));
  // One header, one line per tick or fault, each a complete line.
  const std::string raw = ReadAll(dir + "/journal.jsonl");
  EXPECT_EQ(Lines(raw).size(), 7u);
  EXPECT_EQ(raw.back(), '\n');

  ActorCheckpoint got;
  const JournalContents c = ActorJournalFile::Read(dir, Header(), &got);
  EXPECT_FALSE(c.torn_tail);
  EXPECT_EQ(c.header.scenario, "ipast_illustrative");
  EXPECT_EQ(c.header.seed, 0x8000000000000005ULL);
  EXPECT_EQ(c.header.n_s, 3);
  EXPECT_EQ(c.header.n_p, 9);
  EXPECT_EQ(c.header.final_tick, 800);
  ASSERT_EQ(c.ticks.size(), ticks.size());
  for (std::size_t i = 0; i < ticks.size(); ++i) ExpectSameTick(ticks[i], c.ticks[i]);
  ASSERT_EQ(c.faults.size(), 2u);
  EXPECT_EQ(c.faults[0].tick, 2);
  EXPECT_EQ(c.faults[0].kind, "kill");
  EXPECT_EQ(c.faults[1].tick, 4);
  EXPECT_EQ(c.faults[1].kind, "stop");
  ExpectSameCheckpoint(state, got);
  // The journal alone, without its state.
  EXPECT_EQ(ActorJournalFile::Read(dir, Header(), nullptr).ticks.size(), 4u);

  // A later state replaces the earlier one.
  ActorCheckpoint later = state;
  later.tick = 322;
  ActorJournalFile::Open(dir).WriteState(later);
  ActorJournalFile::Read(dir, Header(), &got);
  EXPECT_EQ(got.tick, 322);

  // Create again: a new, empty journal, and no state; with no tick journaled there is no state
  // to read (an actor that died in its first tick starts afresh).
  ActorJournalFile fresh = ActorJournalFile::Create(dir, Header());
  EXPECT_FALSE(fs::exists(dir + "/state.json"));
  ActorCheckpoint untouched;
  untouched.tick = 99;
  EXPECT_TRUE(ActorJournalFile::Read(dir, Header(), &untouched).ticks.empty());
  EXPECT_EQ(untouched.tick, 99);
  // One journaled tick without its state: the actor died between the two writes of tick 0,
  // so there is no state yet (tick -1).
  fresh.AppendTick(ticks[0]);
  got.tick = 5;
  EXPECT_EQ(ActorJournalFile::Read(dir, Header(), &got).ticks.size(), 1u);
  EXPECT_EQ(got.tick, -1);
  // Two journaled ticks without a state are refused: a state was written after the first.
  fresh.AppendTick(ticks[1]);
  const std::string no_state = ErrorOf([&] { ActorJournalFile::Read(dir, Header(), &got); });
  EXPECT_NE(no_state.find("no actor state"), std::string::npos) << no_state;
  // A state file that was edited is refused, naming the file.
  fresh.WriteState(state);
  {
    nlohmann::json j = nlohmann::json::parse(ReadAll(dir + "/state.json"));
    j["covariance"][0][0] = 0.5;
    WriteAll(dir + "/state.json", j.dump() + "\n");
  }
  const std::string edited = ErrorOf([&] { ActorJournalFile::Read(dir, Header(), &got); });
  EXPECT_NE(edited.find("state.json: its digest does not match its contents"), std::string::npos)
      << edited;
}

TEST(ActorJournalFile, ATornLastLineIsIgnoredAndCutOffBeforeAppending) {
  TempDir tmp;
  const std::string dir = tmp.path();
  const std::vector<JournalTick> ticks = SampleTicks();
  ActorJournalFile jf = ActorJournalFile::Create(dir, Header());
  jf.AppendTick(ticks[0]);
  jf.AppendTick(ticks[1]);
  const std::string path = dir + "/journal.jsonl";
  const std::string whole = ReadAll(path);
  // Open on an intact journal cuts nothing.
  ActorJournalFile::Open(dir);
  EXPECT_EQ(ReadAll(path), whole);
  // The actor died half-way through tick 2's line.
  {
    std::ofstream f(path, std::ios::app | std::ios::binary);
    f << R"({"type":"tick","tick":2,"changes":[],"reports":[[0,2,2,2,2,3,tr)";
  }
  JournalContents c = ActorJournalFile::Read(dir, Header(), nullptr);
  EXPECT_TRUE(c.torn_tail);
  ASSERT_EQ(c.ticks.size(), 2u);
  ExpectSameTick(ticks[1], c.ticks[1]);
  // Even a torn line that happens to parse is not taken: it has no newline.
  WriteAll(path, whole + R"({"type":"fault","tick":9,"kind":"kill"})");
  c = ActorJournalFile::Read(dir, Header(), nullptr);
  EXPECT_TRUE(c.torn_tail);
  EXPECT_TRUE(c.faults.empty());

  // The restarted actor appends after cutting the torn line off.
  ActorJournalFile again = ActorJournalFile::Open(dir);
  EXPECT_EQ(ReadAll(path), whole);
  again.AppendTick(ticks[2]);
  c = ActorJournalFile::Read(dir, Header(), nullptr);
  EXPECT_FALSE(c.torn_tail);
  ASSERT_EQ(c.ticks.size(), 3u);
  ExpectSameTick(ticks[2], c.ticks[2]);
  EXPECT_TRUE(c.faults.empty());
}

TEST(ActorJournalFile, ACorruptLineIsRefusedWithItsLineNumber) {
  TempDir tmp;
  const std::string dir = tmp.path();
  const std::vector<JournalTick> ticks = SampleTicks();
  ActorJournalFile jf = ActorJournalFile::Create(dir, Header());
  for (const JournalTick& t : ticks) jf.AppendTick(t);
  const std::string path = dir + "/journal.jsonl";
  const std::vector<std::string> good = Lines(ReadAll(path));
  ASSERT_EQ(good.size(), 5u);
  struct Case {
    std::size_t line;  // 0-based
    std::string text;
  };
  const Case cases[] = {
      {2, "this is not json"},
      {2, good[2].substr(0, good[2].size() / 2)},  // a cut line in the middle (not the last)
      {1, R"({"type":"tick","tick":0,"changes":[],"reports":[],"digest":"xyz"})"},
      {3, R"({"type":"tick","tick":2,"changes":[],"reports":[[0,2,2,9,0,0,false,0.0]],"digest":"0000000000000000"})"},
      {3, R"({"type":"tick","tick":2,"changes":[],"digest":"0000000000000000"})"},
      {2, R"({"type":"plan","tick":1})"},
      {4, "garbage"},  // the last line, but complete (with its newline): corrupt, not torn
      {0, good[1]},    // the first line is not the header
  };
  for (const Case& k : cases) {
    std::vector<std::string> lines = good;
    lines[k.line] = k.text;
    WriteAll(path, Join(lines));
    const std::string e = ErrorOf([&] { ActorJournalFile::Read(dir, Header(), nullptr); });
    const std::string where = "journal.jsonl:" + std::to_string(k.line + 1) + ": ";
    EXPECT_NE(e.find(where), std::string::npos) << k.text << " -> " << e;
  }
  // An empty journal has no header.
  WriteAll(path, "");
  EXPECT_NE(ErrorOf([&] { ActorJournalFile::Read(dir, Header(), nullptr); }).find("no header line"),
            std::string::npos);
  // No journal at all.
  fs::remove(path);
  EXPECT_NE(ErrorOf([&] { ActorJournalFile::Read(dir, Header(), nullptr); }).find("no actor journal"),
            std::string::npos);
  EXPECT_THROW(ActorJournalFile::Open(dir), std::runtime_error);
}

TEST(ActorJournalFile, AJournalOfAnotherMissionIsRefused) {
  TempDir tmp;
  const std::string dir = tmp.path();
  ActorJournalFile::Create(dir, Header()).AppendTick(SampleTicks()[0]);
  ASSERT_NO_THROW(ActorJournalFile::Read(dir, Header(), nullptr));
  using Edit = void (*)(JournalHeader&);
  const Edit edits[] = {
      [](JournalHeader& h) { h.seed += 1; },
      [](JournalHeader& h) { h.scenario = "ipast_doors"; },
      [](JournalHeader& h) { h.n_s = 2; },
      [](JournalHeader& h) { h.n_p = 36; },
      [](JournalHeader& h) { h.final_tick = 801; },
  };
  for (Edit edit : edits) {
    JournalHeader other = Header();
    edit(other);
    const std::string e = ErrorOf([&] { ActorJournalFile::Read(dir, other, nullptr); });
    EXPECT_NE(e.find("journal.jsonl:1: the journal is of another mission"), std::string::npos) << e;
  }
}

// ---- 6. Replay ---------------------------------------------------------------------------------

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

// ---- 5. Kill and restart in the in-process engine ----------------------------------------------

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
