// A sensor agent's schedule through scripted ports: it reports only once its truth sample is
// in, takes the revised sample when the tick-done commanded it, refuses a stale or future
// tick-done, strikes its injected fault, and names what it waited for when a wait ends.
#include <gtest/gtest.h>

#include <cmath>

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

// Dropped by tick k-1's tick-done, a sensor gets no sample of tick k: it reports its presence
// (no measurement, its noise stream not drawn) at once; taken back, its first sample is the
// revised one (the field withheld the plain one).
TEST(SensorRole, ADroppedSensorReportsItsPresenceAndTakesTheRevisedSampleBack) {
  Harness h;
  SensorRole role(h.m, h.m.Sensors()[0], h.ports, {});
  SensorNode twin = h.m.Sensors()[0];
  const int v = twin.vertex();
  h.ports.truth.push_back(h.Truth(0, v, false));
  role.Advance();
  ASSERT_EQ(h.ports.reports.size(), 1u);
  twin.Report(0, 0.4);
  mission::TickDone d;
  d.dropped = {0};
  for (int k = 0; k <= 1; ++k) {  // ticks 1 and 2: presence only
    d.tick = k;
    h.ports.done.push_back(d);
  }
  mission::Progress p = role.Advance();
  EXPECT_EQ(p.wait.input, Input::kTickDone);
  EXPECT_EQ(p.wait.key, 3);
  EXPECT_EQ(role.presence_reports(), 2);
  ASSERT_EQ(h.ports.reports.size(), 3u);
  for (int k = 1; k <= 2; ++k) {
    const SensorReport& r = h.ports.reports[k];
    EXPECT_EQ(r.tick, k);
    EXPECT_FALSE(r.has_measurement);
    EXPECT_EQ(r.vertex, v);
    EXPECT_EQ(r.seq, k);
  }
  d.tick = 2;
  d.dropped.clear();
  h.ports.done.push_back(d);
  // A stale plain sample of tick 1 (sent before the loss) and a plain one of tick 3 are passed
  // over: tick 3's sample is the revised one.
  h.ports.truth.push_back(h.Truth(1, v, false));
  h.ports.truth.push_back(h.Truth(3, v, false, 9.0));
  p = role.Advance();
  EXPECT_EQ(p.wait.input, Input::kTruth);
  EXPECT_EQ(h.ports.reports.size(), 3u);
  h.ports.truth.push_back(h.Truth(3, v, true, 0.7));
  role.Advance();
  ASSERT_EQ(h.ports.reports.size(), 4u);
  EXPECT_EQ(h.ports.reports[3].tick, 3);
  twin.Presence(1);
  twin.Presence(2);
  EXPECT_EQ(h.ports.reports[3].z, twin.Report(3, 0.7).z);  // the noise stream went on unbroken
}

// Realtime: a clock tick outside the mission, or whose time is not its tick's, is refused and
// counted, so a forged stop cannot end the sensor; the field's own stop does.
TEST(SensorRole, ARealtimeSensorRefusesAForgedStopAndEndsOnTheFieldsOwn) {
  Harness h;
  mission::RoleOptions ro;
  ro.realtime = true;
  SensorRole role(h.m, h.m.Sensors()[0], h.ports, ro);
  const double dt = h.m.ipast.dt_kf;
  h.ports.clock.push_back({2000000000, 2000000000 * dt, true});  // far future
  h.ports.clock.push_back({-1, -dt, true});                      // negative
  h.ports.clock.push_back({5, 7 * dt, true});                    // time of another tick
  h.ports.clock.push_back({5, std::nan(""), true});              // not finite
  mission::Progress p = role.Advance();
  EXPECT_FALSE(p.finished);
  const RejectCounter& n = role.inbound().counter();
  EXPECT_EQ(n.count(Reject::kFutureTick), 1u);
  EXPECT_EQ(n.count(Reject::kNegativeTick), 1u);
  EXPECT_EQ(n.count(Reject::kInconsistent), 1u);
  EXPECT_EQ(n.count(Reject::kNonFinite), 1u);
  h.ports.clock.push_back({5, 5 * dt, true});
  p = role.Advance();
  EXPECT_TRUE(p.finished);
  EXPECT_TRUE(role.failure().empty());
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
  EXPECT_EQ(role2.failure(), "the tick-done of tick 0 did not come within 20 s");
  // A signal is not a missed bound.
  ScriptedSensor ports3;
  SensorRole role3(h.m, h.m.Sensors()[0], ports3, {});
  role3.Advance();
  role3.WaitEnded(mission::WaitEnd::kShutdown, mission::Peer::kNone);
  EXPECT_EQ(role3.failure(), "stopped by a signal while waiting for the truth sample of tick 0");
}

}  // namespace
}  // namespace ipas
