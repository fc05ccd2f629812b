// What a scenario needs beyond its keys' ranges: sizes that fit each other, and the memory and
// processes of its mission against a machine (config/scenario_limits.h).
#include "config/scenario_limits.h"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>

#include "config/scenario.h"
#include "config/yaml_reader.h"
#include "refusal.h"
#include "field/basis.h"
#include "field/grid.h"
#include "ipas/problem.h"

namespace ipas::config {
namespace {

TEST(ScenarioLimits, SizesThatCannotRunAreRefusedWithThePathAndTheLimit) {
  // More bases than grid vertices: H^T H is singular (the program aborted in GridCovariance).
  EXPECT_EQ(Refusal("grid: {n_r: 20}\nfield: {n_p: 441}"),
            "field.n_p: must be at most N_G = grid.n_r^2 (400): with more bases than grid "
            "vertices P_grid = (H^T R^-1 H)^-1 does not exist, got 441");
  EXPECT_EQ(Refusal("grid: {n_r: 20}\nfield: {n_p: 400}"), "(accepted)");
  // A small grid with as many bases: the default N_P (36) read before field: must not count.
  EXPECT_EQ(Refusal("grid: {n_r: 5}\nfield: {n_p: 25}"), "(accepted)");
  EXPECT_EQ(Refusal("grid: {n_r: 5}"),
            "field.n_p: must be at most N_G = grid.n_r^2 (25): with more bases than grid "
            "vertices P_grid = (H^T R^-1 H)^-1 does not exist, got 36");
  // One DDS instance per sensor.
  EXPECT_EQ(Refusal("sensors: {n_s: 100000}"),
            "sensors.n_s: must be at most 128 (the DDS QoS profiles hold one instance per "
            "sensor, 128 at most), got 100000");
  EXPECT_EQ(Refusal("sensors: {n_s: 128}"), "(accepted)");
  // The time-expanded planner's 32-bit state numbers: 10^6 vertices x 4001 layers.
  const std::string big = "kind: ipast\ngrid: {n_r: 1000}\ntime: {t_final: 1000}\n";
  EXPECT_EQ(Refusal(big + "ipast: {planner: wait}"),
            "time.t_final: with ipast.planner: wait the time-expanded graph of the first window "
            "has N_G 1000000 x 4001 layers = 4e+09 states, more than the planner's 2147483646 "
            "(a shorter t_final, a longer time.dt_s, a coarser grid or planner: nowait)");
  EXPECT_EQ(Refusal(big + "ipast: {planner: nowait}"), "(accepted)");
}

TEST(ScenarioLimits, ProblemsBuiltInCodeThrowInsteadOfAborting) {
  const field::Grid grid(20);
  field::BasisOptions o;
  o.n_p = 441;
  EXPECT_THROW(StaticProblem(grid, field::BasisSet(o, -1, 1), 0, 399, 1.0, 0.1),
               std::invalid_argument);
  // Wide bases (theta_guess just above the noise) overlap until H^T H is indefinite in floating
  // point: the LDLT passes and P_grid had negative variances. Only building the problem shows it.
  const Scenario wide = ParseScenario("field: {n_p: 225, theta_guess: 0.11}");
  try {
    MakeProblem(wide);
    ADD_FAILURE() << "wide bases were accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("field: P_grid = (H^T R^-1 H)^-1 does not exist", 0), 0u)
        << e.what();
  }
  EXPECT_NO_THROW(MakeProblem(ParseScenario("field: {n_p: 36, theta_guess: 0.11}")));
}

TEST(ScenarioLimits, MemoryIsEstimatedFromTheDominantAllocations) {
  // Static IPAS on 1000 x 1000 vertices with 10^4 bases: H alone is 8 B x 10^6 x 10^4.
  const Scenario s = ParseScenario("grid: {n_r: 1000}\nfield: {n_p: 10000}\nsensors: {n_s: 4}");
  const double h = 8.0 * 1e6 * 1e4;
  const MemoryEstimate in = EstimateMemory(s, WholeMission(s, true));
  const MemoryEstimate dist = EstimateMemory(s, WholeMission(s, false));
  ASSERT_FALSE(in.parts.empty());
  EXPECT_EQ(in.parts.front().key, "grid.n_r");
  EXPECT_GE(in.total, h);
  EXPECT_LT(in.total, 2 * h);
  // Every mission process builds its own H: field, actor and 4 sensors.
  EXPECT_GE(dist.total, 6 * h);
  EXPECT_EQ(dist.parts.front().key, "grid.n_r");

  const ProcessShare share = WholeMission(s, false);
  Machine small;
  small.available_bytes = dist.total / 2;
  const util::OptionProblems p = CheckMachine(s, share, small);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].key, "grid.n_r");
  EXPECT_NE(p[0].message.find("needs about " + FormatBytes(dist.total)), std::string::npos)
      << p[0].message;
  EXPECT_NE(p[0].message.find("than the " + FormatBytes(small.available_bytes) + " this machine"),
            std::string::npos)
      << p[0].message;
  EXPECT_NE(p[0].message.find("in 6 processes"), std::string::npos) << p[0].message;
  Machine big;
  big.available_bytes = dist.total * 1.01;
  EXPECT_TRUE(CheckMachine(s, share, big).empty());

  // IPAST over 10^6 ticks with 10^4 bases: the field's history of Theta dominates.
  const Scenario t = ParseScenario(
      "kind: ipast\ngrid: {n_r: 100}\nfield: {n_p: 10000}\n"
      "time: {t_final: 50000, dt_kf: 0.05, dt_s: 2.5}");
  const MemoryEstimate te = EstimateMemory(t, WholeMission(t, true));
  ASSERT_FALSE(te.parts.empty());
  EXPECT_EQ(te.parts.front().key, "time.t_final");
  EXPECT_GE(te.parts.front().bytes, 8.0 * 1e4 * (1e6 + 1));
  EXPECT_NE(te.parts.front().what.find("history of Theta"), std::string::npos);
}

TEST(ScenarioLimits, TheShippedScenariosFitInAGigabyte) {
  Machine m;
  m.available_bytes = 1e9;
  for (const char* f : {"ipas_illustrative", "ipas_parameter_rich", "ipast_illustrative",
                        "ipast_doors", "ipast_long_ns25", "ipast_faults"}) {
    const Scenario s = LoadScenario(std::string(IPAS_SOURCE_DIR) + "/configs/" + f + ".yaml");
    EXPECT_TRUE(CheckMachine(s, WholeMission(s, false), m).empty()) << f;
    EXPECT_GT(EstimateMemory(s, WholeMission(s, false)).total, 0.0) << f;
  }
}

TEST(ScenarioLimits, ProcessesAreCheckedAgainstTheTaskLimit) {
  const Scenario s = ParseScenario("sensors: {n_s: 10}");
  Machine m;
  m.max_tasks = 100;  // 12 processes start about 12 x kTasksPerProcess threads
  const util::OptionProblems p = CheckMachine(s, WholeMission(s, false), m);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].key, "sensors.n_s");
  EXPECT_NE(p[0].message.find("12 processes"), std::string::npos) << p[0].message;
  EXPECT_NE(p[0].message.find("RLIMIT_NPROC 100"), std::string::npos) << p[0].message;
  EXPECT_TRUE(CheckMachine(s, WholeMission(s, true), m).empty());  // one process
  m.max_tasks = 12.0 * kTasksPerProcess;
  EXPECT_TRUE(CheckMachine(s, WholeMission(s, false), m).empty());
}

TEST(ScenarioLimits, TheSensorLimitIsTheQosProfilesInstanceLimit) {
  std::ifstream in(std::string(IPAS_SOURCE_DIR) + "/configs/qos/ipas_profiles.xml");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string xml = ss.str();
  const std::regex re("<max_instances>([0-9]+)</max_instances>");
  int seen = 0;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), re); it != std::sregex_iterator();
       ++it, ++seen)
    EXPECT_EQ(std::stoi((*it)[1]), MissionLimits::max_sensors);
  EXPECT_GT(seen, 0);
}

TEST(ScenarioLimits, ThisMachineIsRead) {
  const Machine m = Machine::Here();
  EXPECT_GT(m.available_bytes, 0.0);
  EXPECT_LT(m.available_bytes, 1e15);  // MemAvailable was found (Linux)
  EXPECT_GT(m.max_tasks, 0.0);
}

}  // namespace
}  // namespace ipas::config
