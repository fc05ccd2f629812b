// Static IPAS as node cores: the lockstep engine's sensors, the actor's input checks and the
// measure-function driver, against independent replays.
#include "mission/inproc_engine.h"
#include "ipas/static_nodes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>

#include "config/scenario.h"
#include "ipas/mission.h"
#include "util/rng.h"

namespace ipas {
namespace {

struct Fixture {
  config::Scenario sc = config::DefaultScenario();
  StaticProblem pb = config::MakeProblem(sc);
  Eigen::VectorXd theta = config::TruthTheta(sc);
  Eigen::VectorXd c_true = pb.FieldOnGrid(theta);
};

// Runs the in-process lockstep by hand, keeping every tick's reports.
std::vector<std::vector<SensorReport>> RecordReports(const Fixture& f, IpasResult* result) {
  std::vector<SensorNode> sensors = MakeStaticSensors(f.pb, f.sc.ipas, f.sc.seed);
  StaticActorNode actor(f.pb, f.sc.ipas);
  std::vector<std::vector<SensorReport>> all;
  for (int tick = 0; !actor.done(); ++tick) {
    std::vector<SensorReport> reports;
    for (SensorNode& s : sensors) reports.push_back(s.Report(tick, f.c_true[s.vertex()]));
    all.push_back(reports);
    const ActorStep step = actor.Tick(tick, reports);
    for (const SensorCommand& c : step.commands) sensors[c.sensor_id].OnCommand(c);
  }
  *result = actor.result();
  return all;
}

TEST(StaticNodes, EachMeasurementIsTheTruthPlusItsOwnSensorsNoiseStream) {
  // GIVEN the illustrative mission WHEN the engine runs THEN iteration l's measurement by sensor
  // k is c(x_v) + sigma * (the next draw of sensor k's own stream), replayed here independently.
  Fixture f;
  IpasResult r;
  const auto reports = RecordReports(f, &r);
  std::map<int, util::Rng> streams;
  int measured = 0;
  for (std::size_t t = 0; t < reports.size(); ++t) {
    for (const SensorReport& rep : reports[t]) {
      if (!rep.has_measurement) continue;
      auto it = streams.find(rep.sensor_id);
      if (it == streams.end())
        it = streams.emplace(rep.sensor_id, util::Rng(util::MixSeed(
                 {f.sc.seed, 0x5E25, static_cast<std::uint64_t>(rep.sensor_id)}))).first;
      const double expect = f.c_true[rep.vertex] + f.pb.noise_std * it->second.Normal();
      EXPECT_EQ(rep.z, expect) << "tick " << t << " sensor " << rep.sensor_id;
      ++measured;
    }
  }
  EXPECT_EQ(measured, r.total_measurements);
  // The same mission through the in-process engine gives the same iterations.
  const StaticMissionResult m = mission::RunInProcess(f.pb, f.sc.ipas, f.theta, f.sc.seed);
  ASSERT_EQ(m.ipas.iterations.size(), r.iterations.size());
  for (std::size_t i = 0; i < r.iterations.size(); ++i) {
    EXPECT_EQ(m.ipas.iterations[i].z, r.iterations[i].z);
    EXPECT_EQ(m.ipas.iterations[i].path, r.iterations[i].path);
  }
}

TEST(StaticNodes, OnlyTheSensorsAnIterationNeedsArePlacedTheRestStandDown) {
  Fixture f;
  IpasResult r;
  const auto reports = RecordReports(f, &r);
  ASSERT_EQ(reports.size(), r.iterations.size());
  for (std::size_t t = 0; t < reports.size(); ++t) {
    int placed = 0;
    for (const SensorReport& rep : reports[t]) {
      if (rep.has_measurement) {
        // Sensors 0..|L|-1 measure, in id order, at the vertices the record lists.
        EXPECT_EQ(rep.sensor_id, placed);
        EXPECT_EQ(r.iterations[t].sensors[placed], rep.vertex);
        ++placed;
      } else {
        EXPECT_EQ(rep.state, SensorState::kIdle);
      }
    }
    EXPECT_EQ(placed, static_cast<int>(r.iterations[t].sensors.size()));
    EXPECT_LE(placed, f.sc.ipas.n_s);
  }
  EXPECT_EQ(reports[0].size(), static_cast<std::size_t>(f.sc.ipas.n_s));
  EXPECT_EQ(r.iterations[0].sensors, std::vector<int>{f.pb.start});
}

TEST(StaticNodes, MalformedReportsAreDroppedAndCountedAndChangeNothing) {
  // GIVEN the reports of a clean run WHEN each tick also carries malformed reports THEN the
  // actor drops and counts every one and its iterations equal the clean run's.
  Fixture f;
  IpasResult clean;
  const auto reports = RecordReports(f, &clean);
  StaticActorNode actor(f.pb, f.sc.ipas);
  int junk = 0;
  for (int tick = 0; !actor.done(); ++tick) {
    std::vector<SensorReport> rs = reports[tick];
    SensorReport placed = rs[0];  // sensor 0 is placed at every iteration here
    ASSERT_TRUE(placed.has_measurement);
    SensorReport bad_id = placed;
    bad_id.sensor_id = f.sc.ipas.n_s;
    SensorReport neg_id = placed;
    neg_id.sensor_id = -1;
    SensorReport stale = placed;
    stale.tick = tick - 1;
    SensorReport future = placed;
    future.tick = tick + 1;
    SensorReport duplicate = placed;
    duplicate.z += 100.0;
    rs.push_back(bad_id);
    rs.push_back(neg_id);
    rs.push_back(stale);
    rs.push_back(future);
    rs.insert(rs.begin() + 1, duplicate);  // after the real one: the first report of an id counts
    // A measurement from another vertex than the commanded one (or from a stood-down sensor).
    SensorReport wrong_vertex = placed;
    wrong_vertex.vertex = (placed.vertex + 1) % f.pb.grid.size();
    wrong_vertex.sensor_id = f.sc.ipas.n_s - 1;
    rs.push_back(wrong_vertex);
    junk += 6;
    actor.Tick(tick, rs);
  }
  EXPECT_EQ(actor.dropped_reports(), junk);
  ASSERT_EQ(actor.result().iterations.size(), clean.iterations.size());
  for (std::size_t i = 0; i < clean.iterations.size(); ++i) {
    EXPECT_EQ(actor.result().iterations[i].z, clean.iterations[i].z);
    EXPECT_EQ(actor.result().iterations[i].variance, clean.iterations[i].variance);
  }
}

TEST(StaticNodes, ANonFiniteMeasurementIsDroppedNotApplied) {
  Fixture f;
  IpasResult clean;
  const auto reports = RecordReports(f, &clean);
  StaticActorNode actor(f.pb, f.sc.ipas);
  std::vector<SensorReport> first = reports[0];
  first[0].z = std::numeric_limits<double>::infinity();
  actor.Tick(0, first);
  EXPECT_EQ(actor.dropped_reports(), 1);
  ASSERT_EQ(actor.result().iterations.size(), 1u);
  EXPECT_TRUE(actor.result().iterations[0].z.empty());
  EXPECT_EQ(actor.result().total_measurements, 0);
}

}  // namespace
}  // namespace ipas
