// A sensor agent's schedule through scripted ports: it reports only once its truth sample is
// in, takes the revised sample when the tick-done commanded it, refuses a stale or future
// tick-done, strikes its injected fault, and names what it waited for when a wait ends.
#include <gtest/gtest.h>

#include "mission/sensor_role.h"
#include "scripted_ports.h"

namespace ipas {
namespace {

using mission::Input;
using mission::SensorRole;
using test_support::ScriptedSensor;

struct Harness {
  Harness() : m(test_support::MissionOf("ipast_illustrative.yaml")) {}
  mission::TruthSample Truth(int tick, int vertex, bool revised, double c = 0.4) const {
    mission::TruthSample t;
    t.sensor_id = 0;
    t.tick = tick;
    t.vertex = vertex;
    t.measure = true;
    t.c = c;
    t.revised = revised;
    return t;
  }
  mission::MissionSetup m;
  ScriptedSensor ports;
};

TEST(SensorRole, ReportsOnlyWithItsTruthSampleAndWithItsOwnNoise) {
  Harness h;
  SensorRole role(h.m, h.m.Sensors()[0], h.ports, {});
  mission::Progress p = role.Advance();
  ASSERT_FALSE(p.finished);
  EXPECT_EQ(p.wait.input, Input::kTruth);
  EXPECT_EQ(p.wait.peer, mission::Peer::kField);
  EXPECT_TRUE(h.ports.reports.empty());
  SensorNode twin = h.m.Sensors()[0];
  h.ports.truth.push_back(h.Truth(0, twin.vertex(), false));
  p = role.Advance();
  ASSERT_EQ(h.ports.reports.size(), 1u);
  const SensorReport want = twin.Report(0, 0.4);
  EXPECT_EQ(h.ports.reports[0].z, want.z);  // c + the sensor's own noise stream
  EXPECT_EQ(h.ports.reports[0].seq, 0);
  EXPECT_EQ(p.wait.input, Input::kTickDone);
  EXPECT_EQ(p.wait.key, 1);
}

TEST(SensorRole, ACommandedSensorUsesTheRevisedSampleAndRefusesStaleTickDones) {
  Harness h;
  SensorRole role(h.m, h.m.Sensors()[0], h.ports, {});
  SensorNode twin = h.m.Sensors()[0];
  h.ports.truth.push_back(h.Truth(0, twin.vertex(), false));
  role.Advance();
  twin.Report(0, 0.4);
  // A stale tick-done (tick -1 is negative; tick 5 from the future) is refused and counted.
  mission::TickDone future;
  future.tick = 5;
  h.ports.done.push_back(future);
  mission::Progress p = role.Advance();
  EXPECT_EQ(p.wait.input, Input::kTickDone);
  EXPECT_EQ(role.inbound().counter().count(Reject::kFutureTick), 1u);
  // Tick 0's tick-done commands sensor 0 to another vertex.
  mission::TickDone d;
  d.tick = 0;
  SensorCommand c;
  c.sensor_id = 0;
  c.target_vertex = (twin.vertex() + 3) % h.m.problem->grid.size();
  c.issued_tick = 0;
  c.arrive_tick = 0;
  d.commands.push_back(c);
  h.ports.done.push_back(d);
  // The unrevised sample of tick 1 (sent before the tick-done) is passed over.
  h.ports.truth.push_back(h.Truth(1, twin.vertex(), false, 9.0));
  h.ports.truth.push_back(h.Truth(1, c.target_vertex, true, 0.7));
  role.Advance();
  ASSERT_EQ(h.ports.reports.size(), 2u);
  twin.OnCommand(c);
  const SensorReport want = twin.Report(1, 0.7);
  EXPECT_EQ(h.ports.reports[1].vertex, c.target_vertex);
  EXPECT_EQ(h.ports.reports[1].z, want.z);
}

TEST(SensorRole, AnInjectedKillStrikesBeforeTheReport) {
  Harness h;
  h.m.faults.push_back({"sensor", 0, 1, "kill", 0.0});
  SensorRole role(h.m, h.m.Sensors()[0], h.ports, {});
  h.ports.truth.push_back(h.Truth(0, h.m.Sensors()[0].vertex(), false));
  role.Advance();
  mission::TickDone d;
  d.tick = 0;
  h.ports.done.push_back(d);
  const mission::Progress p = role.Advance();
  EXPECT_TRUE(p.finished);
  EXPECT_TRUE(role.killed());
  ASSERT_EQ(h.ports.strikes.size(), 1u);
  EXPECT_EQ(h.ports.strikes[0].tick, 1);
  EXPECT_EQ(h.ports.reports.size(), 1u);  // no report of tick 1
}

TEST(SensorRole, AnEndedWaitSaysWhatWasMissingAndWhy) {
  Harness h;
  SensorRole role(h.m, h.m.Sensors()[0], h.ports, {});
  role.Advance();
  role.WaitEnded(mission::WaitEnd::kPeerGone, mission::Peer::kField);
  EXPECT_EQ(role.failure(),
            "the field simulator is gone (its liveliness lapsed) while waiting for the truth "
            "sample of tick 0");
  ScriptedSensor ports2;
  SensorRole role2(h.m, h.m.Sensors()[0], ports2, {});
  ports2.truth.push_back(h.Truth(0, h.m.Sensors()[0].vertex(), false));
  role2.Advance();
  role2.WaitEnded(mission::WaitEnd::kExpired, mission::Peer::kNone);
  EXPECT_EQ(role2.failure(), "no the tick-done of tick 0 within the bound");
}

}  // namespace
}  // namespace ipas
