// The field simulator's schedule through scripted ports: one tick ahead (tick k+1's samples go
// out before tick k's tick-done), a revised sample for a commanded sensor with the truth at its
// new vertex, the stop tick, and the referee's scores of every published plan.
#include <gtest/gtest.h>

#include "ipas/mission.h"
#include "mission/field_role.h"
#include "scripted_ports.h"

namespace ipas {
namespace {

using mission::FieldRole;
using mission::Input;
using test_support::ScriptedField;

TEST(FieldRole, SendsTickKPlusOneBeforeTickKsTickDoneAndRevisesCommandedSensors) {
  const mission::MissionSetup m = test_support::MissionOf("ipast_illustrative.yaml");
  ScriptedField ports;
  FieldRole role(m, ports, {});
  mission::Progress p = role.Advance();
  ASSERT_FALSE(p.finished);
  EXPECT_EQ(p.wait.input, Input::kTickDone);
  EXPECT_EQ(p.wait.peer, mission::Peer::kActor);
  ASSERT_EQ(ports.truth.size(), static_cast<std::size_t>(2 * m.n_s));  // ticks 0 and 1
  // An independent truth: the same field node, seed and dynamics.
  FieldNode truth(*m.problem, m.dynamics, m.theta0, m.seed);
  const std::vector<SensorNode> s0 = m.Sensors();
  for (int id = 0; id < m.n_s; ++id) {
    EXPECT_EQ(ports.truth[id].tick, 0);
    EXPECT_EQ(ports.truth[id].c, s0[id].Measures(0) ? truth.TrueThreat(s0[id].vertex()) : 0.0);
  }
  truth.Advance();
  mission::TickDone d;
  d.tick = 0;
  SensorCommand c;
  c.sensor_id = 1;
  c.target_vertex = 7;
  d.commands.push_back(c);
  ports.done.push_back(d);
  role.Advance();
  // Tick 1's revised sample for sensor 1 only, at its new vertex; then tick 2's for everyone.
  const std::size_t revised_at = 2 * m.n_s;
  ASSERT_GT(ports.truth.size(), revised_at);
  const mission::TruthSample& r = ports.truth[revised_at];
  EXPECT_TRUE(r.revised);
  EXPECT_EQ(r.sensor_id, 1);
  EXPECT_EQ(r.tick, 1);
  EXPECT_EQ(r.vertex, 7);
  EXPECT_EQ(r.c, r.measure ? truth.TrueThreat(7) : 0.0);
  EXPECT_EQ(ports.truth.size(), revised_at + 1 + m.n_s);
  EXPECT_EQ(ports.truth.back().tick, 2);
  EXPECT_FALSE(ports.truth.back().revised);
  // Tick 2's sample for sensor 1: at its new vertex, with the truth of tick 2 there.
  truth.Advance();
  const mission::TruthSample& t2 = ports.truth[revised_at + 1 + 1];
  EXPECT_EQ(t2.sensor_id, 1);
  EXPECT_EQ(t2.vertex, 7);
  EXPECT_EQ(t2.c, t2.measure ? truth.TrueThreat(7) : 0.0);
  EXPECT_TRUE(t2.measure);
}

// A tick-done that drops a sensor: nothing is written to it from the next sample on, while the
// others go on; when it leaves the list, its next sample comes revised (the plain one was
// withheld), and from then on as before.
TEST(FieldRole, WritesNothingToADroppedSensorAndRevisesItsFirstSampleBack) {
  const mission::MissionSetup m = test_support::MissionOf("ipast_illustrative.yaml");
  ASSERT_EQ(m.n_s, 2);
  ScriptedField ports;
  FieldRole role(m, ports, {});
  role.Advance();  // ticks 0 and 1 out
  auto count = [&](int id, int tick, bool revised) {
    int n = 0;
    for (const mission::TruthSample& t : ports.truth)
      n += t.sensor_id == id && t.tick == tick && t.revised == revised;
    return n;
  };
  auto done = [&](int tick, std::vector<int> dropped) {
    mission::TickDone d;
    d.tick = tick;
    d.dropped = std::move(dropped);
    ports.done.push_back(d);
    role.Advance();
  };
  done(0, {1});  // tick 2's plain samples: sensor 0 only
  EXPECT_EQ(count(0, 2, false), 1);
  EXPECT_EQ(count(1, 2, false), 0);
  done(1, {1});
  done(2, {1});
  for (int k = 2; k <= 4; ++k) EXPECT_EQ(count(1, k, false) + count(1, k, true), 0) << k;
  EXPECT_EQ(role.written()[1], 2);  // ticks 0 and 1, before the loss
  EXPECT_EQ(role.written()[0], 5);  // ticks 0-4
  EXPECT_EQ(role.withheld(), 3);    // sensor 1's plain samples of ticks 2-4
  done(3, {});  // back: tick 4 revised for sensor 1 (its plain one was withheld), plain for 0
  EXPECT_EQ(count(1, 4, true), 1);
  EXPECT_EQ(count(1, 4, false), 0);
  EXPECT_EQ(count(0, 4, false), 1);
  EXPECT_EQ(count(0, 4, true), 0);
  done(4, {});  // tick 5: plain for both, no revision
  EXPECT_EQ(count(1, 5, false), 1);
  EXPECT_EQ(count(1, 5, true), 0);
  // A tick-done naming an unknown or unsorted sensor is refused and counted, not applied.
  mission::TickDone bad;
  bad.tick = 5;
  bad.dropped = {7};
  ports.done.push_back(bad);
  role.Advance();
  EXPECT_EQ(role.inbound().counter().count(Reject::kUnknownSensor), 1u);
}

TEST(FieldRole, AfterTheStopEveryPublishedPlanIsScored) {
  const mission::MissionSetup m = test_support::MissionOf("ipas_illustrative.yaml");
  ScriptedField ports;
  FieldRole role(m, ports, {});
  role.Advance();
  mission::TickDone d;
  d.tick = 0;
  d.done = true;
  d.n_plans = 1;
  ports.done.push_back(d);
  mission::Progress p = role.Advance();
  ASSERT_FALSE(p.finished);
  EXPECT_EQ(p.wait.input, Input::kPlans);
  ASSERT_EQ(ports.clock.size(), 1u);
  EXPECT_TRUE(ports.clock[0].stop);
  PlanRecord plan;
  plan.index = 1;
  plan.l = 1;
  plan.status = planning::PlannerStatus::kExactSolution;
  const planning::PathResult opt =
      StaticTrueOptimum(*m.problem, m.problem->FieldOnGrid(m.theta0));
  plan.vertices = opt.path;
  ports.plans.push_back(plan);
  p = role.Advance();
  ASSERT_TRUE(p.finished);
  ASSERT_EQ(role.scores().stat.scores.size(), 1u);
  // The true optimum's own path scores 0 % suboptimal.
  EXPECT_NEAR(role.scores().stat.scores[0].suboptimality_pct, 0.0, 1e-12);
}

TEST(FieldRole, ALapsedActorAbortsTheMissionWithTheReason) {
  const mission::MissionSetup m = test_support::MissionOf("ipast_illustrative.yaml");
  ScriptedField ports;
  FieldRole role(m, ports, {});
  role.Advance();
  role.WaitEnded(mission::WaitEnd::kPeerGone, mission::Peer::kActor);
  EXPECT_EQ(role.failure(),
            "mission aborted: the actor is gone (its liveliness lapsed) while waiting for the "
            "tick-done of tick 0");
}

}  // namespace
}  // namespace ipas
