// What the actor journal's tests share: bit-for-bit comparisons of reports, checkpoints, plans
// and whole missions, files in a temporary directory, the illustrative IPAST scenario, and a
// driver that runs an actor tick by tick as the in-process engine does, journaling every tick.
// Included by report_ledger_test, actor_checkpoint_test, actor_journal_file_test,
// actor_replay_test and actor_restart_test (each its own executable).
#pragma once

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

namespace ipas::test_support {

namespace fs = std::filesystem;

inline std::uint64_t Bits(double d) {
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

inline SensorReport MakeReport(int id, int seq, int tick = 0) {
  SensorReport r;
  r.sensor_id = id;
  r.seq = seq;
  r.tick = tick;
  return r;
}

inline std::string ReadAll(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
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

inline Driven Drive(const Fixture& f, int n_ticks, int kill_sensor = -1, int kill_tick = -1,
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

inline void ExpectSamePlans(const std::vector<PlanRecord>& a, const std::vector<PlanRecord>& b) {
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

inline void ExpectSameCommands(const std::vector<SensorCommand>& a, const std::vector<SensorCommand>& b,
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

inline void ExpectSameReconfigs(const std::vector<ReconfigRecord>& a, const std::vector<ReconfigRecord>& b) {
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

inline void ExpectSameMembership(const std::vector<MembershipEvent>& a, const std::vector<MembershipEvent>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].tick, b[i].tick);
    EXPECT_EQ(a[i].sensor_id, b[i].sensor_id);
    EXPECT_EQ(a[i].alive, b[i].alive);
    EXPECT_EQ(a[i].reason, b[i].reason);
  }
}

// Everything the actor decides or the referee scores, bit for bit.
inline void ExpectSameMission(const IpastMissionResult& want, const IpastMissionResult& got) {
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

inline SensorFault ActorKill(int tick) {
  SensorFault f;
  f.process = "actor";
  f.sensor_id = -1;
  f.tick = tick;
  f.kind = "kill";
  return f;
}
inline SensorFault SensorKill(int id, int tick) {
  SensorFault f;
  f.sensor_id = id;
  f.tick = tick;
  return f;
}


inline ActorCheckpoint AwkwardCheckpoint() {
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

inline void ExpectSameCheckpoint(const ActorCheckpoint& a, const ActorCheckpoint& b) {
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

}  // namespace ipas::test_support
