// The incoming-sample validators (docs/PROTOCOL.md, Sample validation): every kind of malformed
// sample is refused with its reason, every well-formed one passes, and the counter counts by
// reason.
#include "ipas/validate.h"

#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <set>
#include <string>

namespace ipas {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

ValidationLimits Limits() {
  ValidationLimits l;
  l.n_s = 2;
  l.n_r = 20;   // 400 vertices
  l.n_p = 9;
  l.min_tick = 10;
  l.max_tick = 12;
  return l;
}

SensorReport GoodReport() {
  SensorReport r;
  r.sensor_id = 1;
  r.tick = 11;
  r.state = SensorState::kMeasuring;
  r.vertex = 399;
  r.assigned_basis = 8;
  r.has_measurement = true;
  r.z = 3.5;
  return r;
}

SensorCommand GoodCommand() {
  SensorCommand c;
  c.sensor_id = 0;
  c.target_vertex = 21;
  c.assigned_basis = 4;
  c.issued_tick = 10;
  c.arrive_tick = 50;
  return c;
}

TruthSampleView GoodTruth() {
  TruthSampleView t;
  t.sensor_id = 1;
  t.tick = 12;
  t.vertex = 0;
  t.measure = true;
  t.c = 2.0;
  return t;
}

PlanRecord GoodPlan() {
  PlanRecord p;
  p.index = 1;
  p.l = 0;
  p.ready_tick = 12;
  p.status = planning::PlannerStatus::kExactSolution;
  p.vertices = {0, 1, 21, 21, 22};
  p.estimated_cost = 10.0;
  p.variance = 0.5;
  p.eps1 = 1.0;
  return p;
}

struct Case {
  std::string name;
  std::function<Reject()> run;
  Reject expected;
};

TEST(Validate, WellFormedSamplesPass) {
  const ValidationLimits l = Limits();
  EXPECT_EQ(ValidateReport(GoodReport(), l), Reject::kOk);
  SensorReport idle = GoodReport();
  idle.state = SensorState::kMoving;
  idle.has_measurement = false;
  idle.z = 0.0;
  idle.assigned_basis = -1;
  EXPECT_EQ(ValidateReport(idle, l), Reject::kOk);
  EXPECT_EQ(ValidateCommand(GoodCommand(), l), Reject::kOk);
  SensorCommand down = GoodCommand();
  down.target_vertex = kStandDown;
  down.assigned_basis = -1;
  down.arrive_tick = down.issued_tick;
  EXPECT_EQ(ValidateCommand(down, l), Reject::kOk);
  EXPECT_EQ(ValidateTruth(GoodTruth(), 1, l), Reject::kOk);
  TruthSampleView off = GoodTruth();
  off.measure = false;
  off.c = 0.0;
  EXPECT_EQ(ValidateTruth(off, 1, l), Reject::kOk);
  EXPECT_EQ(ValidatePlan(GoodPlan(), l), Reject::kOk);
  PlanRecord none = GoodPlan();
  none.status = planning::PlannerStatus::kNoPath;
  none.vertices.clear();
  EXPECT_EQ(ValidatePlan(none, l), Reject::kOk);
}

// Each malformed kind, with the reason it must be refused for.
TEST(Validate, EveryMalformedKindIsRefusedWithItsReason) {
  const ValidationLimits l = Limits();
  auto report = [&](std::function<void(SensorReport&)> f) {
    return [=] {
      SensorReport r = GoodReport();
      f(r);
      return ValidateReport(r, l);
    };
  };
  auto command = [&](std::function<void(SensorCommand&)> f) {
    return [=] {
      SensorCommand c = GoodCommand();
      f(c);
      return ValidateCommand(c, l);
    };
  };
  auto truth = [&](std::function<void(TruthSampleView&)> f) {
    return [=] {
      TruthSampleView t = GoodTruth();
      f(t);
      return ValidateTruth(t, 1, l);
    };
  };
  auto plan = [&](std::function<void(PlanRecord&)> f) {
    return [=] {
      PlanRecord p = GoodPlan();
      f(p);
      return ValidatePlan(p, l);
    };
  };
  const Case cases[] = {
      // Sensor reports.
      {"report: unknown sensor id 2", report([](SensorReport& r) { r.sensor_id = 2; }), Reject::kUnknownSensor},
      {"report: negative sensor id", report([](SensorReport& r) { r.sensor_id = -1; }), Reject::kUnknownSensor},
      {"report: huge sensor id", report([](SensorReport& r) { r.sensor_id = 1 << 30; }), Reject::kUnknownSensor},
      {"report: stale tick", report([](SensorReport& r) { r.tick = 9; }), Reject::kStaleTick},
      {"report: future tick", report([](SensorReport& r) { r.tick = 13; }), Reject::kFutureTick},
      {"report: negative tick", report([](SensorReport& r) { r.tick = -5; }), Reject::kNegativeTick},
      {"report: vertex off grid (N_G)", report([](SensorReport& r) { r.vertex = 400; }), Reject::kVertexOffGrid},
      {"report: negative vertex", report([](SensorReport& r) { r.vertex = -1; }), Reject::kVertexOffGrid},
      {"report: NaN z", report([](SensorReport& r) { r.z = kNaN; }), Reject::kNonFinite},
      {"report: +inf z", report([](SensorReport& r) { r.z = kInf; }), Reject::kNonFinite},
      {"report: -inf z", report([](SensorReport& r) { r.z = -kInf; }), Reject::kNonFinite},
      {"report: basis N_P", report([](SensorReport& r) { r.assigned_basis = 9; }), Reject::kBadBasis},
      {"report: basis -2", report([](SensorReport& r) { r.assigned_basis = -2; }), Reject::kBadBasis},
      {"report: state out of enum", report([](SensorReport& r) { r.state = static_cast<SensorState>(7); }), Reject::kBadState},
      {"report: negative state", report([](SensorReport& r) { r.state = static_cast<SensorState>(-1); }), Reject::kBadState},
      {"report: measurement while moving", report([](SensorReport& r) { r.state = SensorState::kMoving; }), Reject::kInconsistent},
      {"report: z without a measurement", report([](SensorReport& r) { r.has_measurement = false; }), Reject::kInconsistent},
      // Sensor commands.
      {"command: unknown sensor id", command([](SensorCommand& c) { c.sensor_id = 5; }), Reject::kUnknownSensor},
      {"command: target off grid", command([](SensorCommand& c) { c.target_vertex = 400; }), Reject::kVertexOffGrid},
      {"command: target -2 (not kStandDown)", command([](SensorCommand& c) { c.target_vertex = -2; }), Reject::kVertexOffGrid},
      {"command: basis N_P", command([](SensorCommand& c) { c.assigned_basis = 9; }), Reject::kBadBasis},
      {"command: arrive before issued", command([](SensorCommand& c) { c.arrive_tick = 9; c.issued_tick = 10; }), Reject::kArriveBeforeIssued},
      {"command: negative arrive", command([](SensorCommand& c) { c.arrive_tick = -1; }), Reject::kNegativeTick},
      {"command: issued in the future", command([](SensorCommand& c) { c.issued_tick = 13; c.arrive_tick = 20; }), Reject::kFutureTick},
      {"command: issued stale", command([](SensorCommand& c) { c.issued_tick = 3; }), Reject::kStaleTick},
      // Truth samples.
      {"truth: another sensor's", truth([](TruthSampleView& t) { t.sensor_id = 0; }), Reject::kWrongSensor},
      {"truth: unknown sensor id", truth([](TruthSampleView& t) { t.sensor_id = 2; }), Reject::kUnknownSensor},
      {"truth: stale tick", truth([](TruthSampleView& t) { t.tick = 1; }), Reject::kStaleTick},
      {"truth: future tick", truth([](TruthSampleView& t) { t.tick = 100; }), Reject::kFutureTick},
      {"truth: vertex off grid", truth([](TruthSampleView& t) { t.vertex = 1000; }), Reject::kVertexOffGrid},
      {"truth: NaN c", truth([](TruthSampleView& t) { t.c = kNaN; }), Reject::kNonFinite},
      {"truth: c when not measuring", truth([](TruthSampleView& t) { t.measure = false; }), Reject::kInconsistent},
      // Plans.
      {"plan: index 0", plan([](PlanRecord& p) { p.index = 0; }), Reject::kBadIndex},
      {"plan: negative l", plan([](PlanRecord& p) { p.l = -1; }), Reject::kBadIndex},
      {"plan: negative ready tick", plan([](PlanRecord& p) { p.ready_tick = -1; }), Reject::kNegativeTick},
      {"plan: ready tick in the future", plan([](PlanRecord& p) { p.ready_tick = 13; }), Reject::kFutureTick},
      {"plan: status out of enum", plan([](PlanRecord& p) { p.status = static_cast<planning::PlannerStatus>(42); }), Reject::kBadState},
      {"plan: solution without a path", plan([](PlanRecord& p) { p.vertices.clear(); }), Reject::kEmptyPath},
      {"plan: vertex off grid", plan([](PlanRecord& p) { p.vertices.push_back(400); }), Reject::kVertexOffGrid},
      {"plan: negative vertex", plan([](PlanRecord& p) { p.vertices[0] = -7; }), Reject::kVertexOffGrid},
      {"plan: a jump (not a neighbour)", plan([](PlanRecord& p) { p.vertices.push_back(99); }), Reject::kNotAdjacent},
      {"plan: row wrap 19 -> 20", plan([](PlanRecord& p) { p.vertices = {19, 20}; }), Reject::kNotAdjacent},
      {"plan: absurdly long path", plan([](PlanRecord& p) { p.vertices.assign(100000, 0); }), Reject::kPathTooLong},
      {"plan: NaN cost", plan([](PlanRecord& p) { p.estimated_cost = kNaN; }), Reject::kNonFinite},
      {"plan: inf variance", plan([](PlanRecord& p) { p.variance = kInf; }), Reject::kNonFinite},
      {"plan: NaN eps1", plan([](PlanRecord& p) { p.eps1 = kNaN; }), Reject::kNonFinite},
      {"plan: negative variance", plan([](PlanRecord& p) { p.variance = -1e-3; }), Reject::kNegativeVariance},
  };
  std::set<std::string> kinds;
  for (const Case& c : cases) {
    EXPECT_EQ(RejectName(c.run()), std::string(RejectName(c.expected))) << c.name;
    kinds.insert(c.name);
  }
  EXPECT_GE(kinds.size(), 20u);
}

TEST(Validate, CounterCountsByReasonAndAdmitsOnlyOk) {
  RejectCounter n;
  EXPECT_TRUE(n.Admit(Reject::kOk));
  EXPECT_FALSE(n.Admit(Reject::kNonFinite));
  EXPECT_FALSE(n.Admit(Reject::kNonFinite));
  EXPECT_FALSE(n.Admit(Reject::kUnknownSensor));
  EXPECT_EQ(n.count(Reject::kNonFinite), 2u);
  EXPECT_EQ(n.total(), 3u);
  EXPECT_EQ(n.Summary(), "unknown_sensor=1 non_finite=2");
  for (Reject r : AllRejects()) EXPECT_STRNE(RejectName(r), "unknown");
  EXPECT_EQ(AllRejects().size(), 18u);
}

TEST(Validate, DegenerateLimitsRefuseEverythingWithoutCrashing) {
  const ValidationLimits zero;  // no sensors, no grid
  EXPECT_EQ(ValidateReport(GoodReport(), zero), Reject::kUnknownSensor);
  EXPECT_EQ(ValidateCommand(GoodCommand(), zero), Reject::kUnknownSensor);
  EXPECT_EQ(ValidateTruth(GoodTruth(), 1, zero), Reject::kUnknownSensor);
  EXPECT_NE(ValidatePlan(GoodPlan(), zero), Reject::kOk);
}

}  // namespace
}  // namespace ipas
