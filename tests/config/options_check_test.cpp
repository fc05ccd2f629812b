// The options checks: a bad struct built in code is refused with the key (relative to the
// struct) and the message, RequireValid throws them, and every check that moved out of the YAML
// loader still refuses the same problem in a scenario with the loader's unchanged message.
#include "ipas/options_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "config/scenario.h"
#include "config/scenario_check.h"
#include "config/yaml_reader.h"
#include "estimation/network_check.h"
#include "field/basis_check.h"
#include "field/dynamics_check.h"

namespace ipas {
namespace {

std::string Refusal(const std::string& yaml) {
  try {
    config::ParseScenario(yaml, "bad.yaml");
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "(accepted)";
}

// "key: message" of the first problem, or "(none)".
std::string First(const util::OptionProblems& p) {
  return p.empty() ? "(none)" : p.front().key + ": " + p.front().message;
}

template <class F>
std::string InvalidArgument(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no exception)";
}

// One moved check: a struct edited in code and the same problem written in a scenario.
template <class Options>
struct Case {
  std::function<void(Options&)> edit;
  std::string in_code;  // "key: message" with the key relative to the struct
  std::string yaml;
  std::string from_yaml;  // the loader's message
};

template <class Options, class Check>
void ExpectCases(const Options& valid, Check check, const std::vector<Case<Options>>& cases) {
  ASSERT_EQ(First(check(valid)), "(none)");
  for (const Case<Options>& c : cases) {
    Options o = valid;
    c.edit(o);
    EXPECT_EQ(First(check(o)), c.in_code) << c.yaml;
    EXPECT_EQ(Refusal(c.yaml), c.from_yaml) << c.yaml;
  }
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(OptionsCheck, IpasOptions) {
  ExpectCases<IpasOptions>(
      IpasOptions{}, [](const IpasOptions& o) { return CheckIpasOptions(o); },
      {
          {[](IpasOptions& o) { o.n_s = 0; }, "n_s: must be an integer in [1, 100000], got 0",
           "sensors: {n_s: 0}", "sensors.n_s: must be an integer in [1, 100000], got 0"},
          {[](IpasOptions& o) { o.n_s = 100001; },
           "n_s: must be an integer in [1, 100000], got 100001", "sensors: {n_s: 100001}",
           "sensors.n_s: must be an integer in [1, 100000], got 100001"},
          {[](IpasOptions& o) { o.lambda_0 = 0.0; }, "lambda_0: must be > 0, got 0",
           "estimation: {lambda_0: 0}", "estimation.lambda_0: must be > 0, got 0"},
          // Not a number: in code the check says so; in YAML the loader, in the same words.
          {[](IpasOptions& o) { o.lambda_0 = kNaN; }, "lambda_0: must be a number > 0, got nan",
           "estimation: {lambda_0: .nan}", "estimation.lambda_0: must be a number > 0, got '.nan'"},
          {[](IpasOptions& o) { o.lambda_1 = 0.5; }, "lambda_1: must be >= 1, got 0.5",
           "ipas: {lambda_1: 0.5}", "ipas.lambda_1: must be >= 1, got 0.5"},
          {[](IpasOptions& o) { o.lambda_2 = 0.5; }, "lambda_2: must be >= 1, got 0.5",
           "ipas: {lambda_2: 0.5}", "ipas.lambda_2: must be >= 1, got 0.5"},
          {[](IpasOptions& o) { o.lambda_2 = 4.0; },
           "lambda_2: must be greater than lambda_1 (5), got 4", "ipas: {lambda_1: 5, lambda_2: 4}",
           "ipas.lambda_2: must be greater than ipas.lambda_1 (5), got 4"},
          {[](IpasOptions& o) { o.gamma = 1.0; }, "gamma: must be in (0, 1), got 1",
           "ipas: {gamma: 1.0}", "ipas.gamma: must be in (0, 1), got 1"},
          {[](IpasOptions& o) { o.gamma = 0.0; }, "gamma: must be in (0, 1), got 0",
           "ipas: {gamma: 0}", "ipas.gamma: must be in (0, 1), got 0"},
          {[](IpasOptions& o) { o.max_iterations = 0; },
           "max_iterations: must be an integer in [1, 100000], got 0", "ipas: {max_iterations: 0}",
           "ipas.max_iterations: must be an integer in [1, 100000], got 0"},
      });
}

TEST(OptionsCheck, IpastOptions) {
  ExpectCases<IpastOptions>(
      IpastOptions{}, [](const IpastOptions& o) { return CheckIpastOptions(o); },
      {
          {[](IpastOptions& o) { o.n_s = 0; }, "n_s: must be an integer in [1, 100000], got 0",
           "kind: ipast\nsensors: {n_s: 0}",
           "sensors.n_s: must be an integer in [1, 100000], got 0"},
          {[](IpastOptions& o) { o.lambda_0 = -1.0; }, "lambda_0: must be > 0, got -1",
           "kind: ipast\nestimation: {lambda_0: -1}", "estimation.lambda_0: must be > 0, got -1"},
          {[](IpastOptions& o) { o.dt_kf = 0.0; }, "dt_kf: must be > 0, got 0",
           "kind: ipast\ntime: {dt_kf: 0}", "time.dt_kf: must be > 0, got 0"},
          {[](IpastOptions& o) { o.dt_m = 0.07; },
           "dt_m: must be a multiple of dt_kf (0.05), got 0.07", "kind: ipast\ntime: {dt_m: 0.07}",
           "time.dt_m: must be a multiple of time.dt_kf (0.05), got 0.07"},
          {[](IpastOptions& o) { o.dt_p = 0.07; },
           "dt_p: must be a multiple of dt_kf (0.05), got 0.07", "kind: ipast\ntime: {dt_p: 0.07}",
           "time.dt_p: must be a multiple of time.dt_kf (0.05), got 0.07"},
          {[](IpastOptions& o) { o.t_final = 1e308; },
           "t_final: must be at most 1000000 ticks of dt_kf (0.05), got 1e+308",
           "kind: ipast\ntime: {t_final: 1e308}",
           "time.t_final: must be at most 1000000 ticks of time.dt_kf (0.05), got 1e+308"},
          {[](IpastOptions& o) { o.dt_r = 1e308; },
           "dt_r: must be at most 1000000 ticks of dt_kf (0.05), got 1e+308",
           "kind: ipast\ntime: {dt_r: 1e308}",
           "time.dt_r: must be at most 1000000 ticks of time.dt_kf (0.05), got 1e+308"},
          {[](IpastOptions& o) { o.dt_kf = 1e308; },
           "t_final: must be at least dt_kf (1e+308), got 40", "kind: ipast\ntime: {dt_kf: 1e308}",
           "time.t_final: must be at least time.dt_kf (1e+308), got 40"},
          {[](IpastOptions& o) { o.dt_m = 0.0; }, "dt_m: must be > 0, got 0",
           "kind: ipast\ntime: {dt_m: 0}", "time.dt_m: must be > 0, got 0"},
          {[](IpastOptions& o) { o.dt_c = -1.0; }, "dt_c: must be >= 0, got -1",
           "kind: ipast\ntime: {dt_c: -1}", "time.dt_c: must be >= 0, got -1"},
          {[](IpastOptions& o) { o.lambda_1 = 0.5; }, "lambda_1: must be >= 1, got 0.5",
           "kind: ipast\nipast: {lambda_1: 0.5}", "ipast.lambda_1: must be >= 1, got 0.5"},
          {[](IpastOptions& o) { o.alpha_m = -1.0; }, "alpha_m: must be >= 0, got -1",
           "kind: ipast\nipast: {alpha_m: -1}", "ipast.alpha_m: must be >= 0, got -1"},
          {[](IpastOptions& o) { o.alpha_w = -0.5; }, "alpha_w: must be >= 0, got -0.5",
           "kind: ipast\nipast: {alpha_w: -0.5}", "ipast.alpha_w: must be >= 0, got -0.5"},
          {[](IpastOptions& o) { o.network.rounds = 0; },
           "network.rounds: must be an integer in [1, 10000], got 0",
           "kind: ipast\nestimation: {rounds: 0}",
           "estimation.rounds: must be an integer in [1, 10000], got 0"},
      });
  // The options ToTicks takes pass the check, and what passes ToTicks takes.
  IpastOptions o;
  o.dt_kf = 1.0;
  o.t_final = 3.0;
  o.dt_m = 1.0;
  o.dt_c = o.dt_p = o.dt_r = 0.0;
  o.dt_s = 1e-10;
  EXPECT_EQ(First(CheckIpastOptions(o)), "dt_s: must be at least dt_kf (1), got 1e-10");
  EXPECT_THROW(ToTicks(o), std::invalid_argument);
  o.dt_s = 1.0;
  EXPECT_EQ(First(CheckIpastOptions(o)), "(none)");
  EXPECT_EQ(ToTicks(o).final_tick, 3);
}

TEST(OptionsCheck, NetworkOptions) {
  using estimation::NetworkOptions;
  ExpectCases<NetworkOptions>(
      NetworkOptions{}, [](const NetworkOptions& o) { return estimation::CheckNetworkOptions(o); },
      {
          {[](NetworkOptions& o) { o.rounds = 10001; },
           "rounds: must be an integer in [1, 10000], got 10001",
           "kind: ipast\nestimation: {rounds: 10001}",
           "estimation.rounds: must be an integer in [1, 10000], got 10001"},
          {[](NetworkOptions& o) { o.radius = 0.0; }, "radius: must be > 0, got 0",
           "kind: ipast\nestimation: {radius: 0}", "estimation.radius: must be > 0, got 0"},
          {[](NetworkOptions& o) { o.kcf_gain = -1.0; }, "kcf_gain: must be >= 0, got -1",
           "kind: ipast\nestimation: {kcf_gain: -1}", "estimation.kcf_gain: must be >= 0, got -1"},
      });
}

TEST(OptionsCheck, BasisOptions) {
  using field::BasisOptions;
  ExpectCases<BasisOptions>(
      BasisOptions{}, [](const BasisOptions& o) { return field::CheckBasisOptions(o); },
      {
          {[](BasisOptions& o) { o.n_p = 10; },
           "n_p: must be a perfect square >= 4 (4, 9, 16, ...), got 10", "field: {n_p: 10}",
           "field.n_p: must be a perfect square >= 4 (4, 9, 16, ...), got 10"},
          {[](BasisOptions& o) { o.n_p = 3; }, "n_p: must be an integer in [4, 10000], got 3",
           "field: {n_p: 3}", "field.n_p: must be an integer in [4, 10000], got 3"},
          {[](BasisOptions& o) { o.theta_guess = 0.0; }, "theta_guess: must be > 0, got 0",
           "field: {theta_guess: 0}", "field.theta_guess: must be > 0, got 0"},
          {[](BasisOptions& o) { o.noise_std = 0.0; }, "noise_std: must be > 0, got 0",
           "sensors: {noise_std: 0}", "sensors.noise_std: must be > 0, got 0"},
          {[](BasisOptions& o) { o.theta_guess = 0.05; },
           "theta_guess: must exceed noise_std (0.1) for the released width formula, got 0.05",
           "field: {theta_guess: 0.05}",
           "field.theta_guess: must exceed sensors.noise_std (0.1) for the released width formula, "
           "got 0.05"},
      });
  BasisOptions text;
  text.width = field::WidthFormula::kText;  // its nu has no theta_guess
  text.theta_guess = 0.05;
  EXPECT_EQ(First(field::CheckBasisOptions(text)), "(none)");
}

TEST(OptionsCheck, DiffusionOptions) {
  using field::DiffusionOptions;
  ExpectCases<DiffusionOptions>(
      DiffusionOptions{},
      [](const DiffusionOptions& o) { return field::CheckDiffusionOptions(o, 4); },
      {
          {[](DiffusionOptions& o) { o.alpha = -1.0; }, "alpha: must be >= 0, got -1",
           "kind: ipast\nfield: {n_p: 4}\ndynamics: {alpha: -1}",
           "dynamics.alpha: must be >= 0, got -1"},
          {[](DiffusionOptions& o) { o.q = 0.0; }, "q: must be > 0, got 0",
           "kind: ipast\nfield: {n_p: 4}\ndynamics: {q: 0}", "dynamics.q: must be > 0, got 0"},
          {[](DiffusionOptions& o) {
             o.alpha_per_basis = {1.0, 2.0};
           },
           "alpha_per_basis: must have 4 entries, got 2",
           "kind: ipast\nfield: {n_p: 4}\ndynamics: {alpha_per_basis: [1, 2]}",
           "dynamics.alpha_per_basis: must have 4 entries, got 2"},
          {[](DiffusionOptions& o) {
             o.alpha_per_basis = {1.0, -2.0, 3.0, 4.0};
           },
           "alpha_per_basis[1]: must be >= 0, got -2",
           "kind: ipast\nfield: {n_p: 4}\ndynamics: {alpha_per_basis: [1, -2, 3, 4]}",
           "dynamics.alpha_per_basis[1]: must be >= 0, got -2"},
      });
  // Empty is "alpha everywhere" in the struct; a written empty list is refused by the loader.
  EXPECT_EQ(Refusal("kind: ipast\ndynamics: {alpha_per_basis: []}"),
            "dynamics.alpha_per_basis: must have 36 entries, got 0");
}

TEST(OptionsCheck, RequireValidThrowsTheFirstProblem) {
  IpasOptions ipas_options;
  ipas_options.n_s = 0;
  ipas_options.gamma = 2.0;
  EXPECT_EQ(CheckIpasOptions(ipas_options).size(), 2u);
  EXPECT_EQ(InvalidArgument([&] { RequireValid(ipas_options); }),
            "n_s: must be an integer in [1, 100000], got 0");
  IpastOptions ipast_options;
  ipast_options.network.radius = -1.0;
  EXPECT_EQ(InvalidArgument([&] { RequireValid(ipast_options); }),
            "network.radius: must be > 0, got -1");
  estimation::NetworkOptions network;
  network.rounds = -3;
  EXPECT_EQ(InvalidArgument([&] { estimation::RequireValid(network); }),
            "rounds: must be an integer in [1, 10000], got -3");
  field::BasisOptions basis;
  basis.n_p = 10;
  EXPECT_EQ(InvalidArgument([&] { field::RequireValid(basis); }),
            "n_p: must be a perfect square >= 4 (4, 9, 16, ...), got 10");
  field::DiffusionOptions dynamics;
  dynamics.q = std::numeric_limits<double>::infinity();
  EXPECT_EQ(InvalidArgument([&] { field::RequireValid(dynamics, 36); }),
            "q: must be a number > 0, got inf");
  // Valid options pass.
  EXPECT_EQ(InvalidArgument([] { RequireValid(IpasOptions{}); }), "(no exception)");
  EXPECT_EQ(InvalidArgument([] { RequireValid(IpastOptions{}); }), "(no exception)");
}

// ---- the scenario's own structs ------------------------------------------------------------

config::Deployment TwoHosts() {
  config::Deployment d;
  d.present = true;
  d.hosts.resize(2);
  d.hosts[0].name = "a";
  d.hosts[0].field_sim = d.hosts[0].actor = true;
  d.hosts[1].name = "b";
  d.hosts[1].sensors = {0, 1};
  return d;
}

const char* kTwoHostsYaml =
    "kind: ipast\nsensors: {n_s: 2}\ndeployment:\n"
    "  hosts: {a: {processes: [field_sim, actor]}, b: {processes: [sensor 0, sensor 1]}}\n";

TEST(OptionsCheck, Truth) {
  using config::TruthSpec;
  ExpectCases<TruthSpec>(
      TruthSpec{}, [](const TruthSpec& t) { return config::CheckTruth(t, 36); },
      {
          {[](TruthSpec& t) {
             t.lo = 5.0;
             t.hi = 1.0;
           },
           "bounds: must be [lo, hi] with lo < hi", "truth: {bounds: [5, 1]}",
           "truth.bounds: must be [lo, hi] with lo < hi"},
          {[](TruthSpec& t) {
             t.kind = "list";
             t.theta = {1.0, 2.0, 3.0};
           },
           "theta: must have 36 entries, got 3", "truth: {kind: list, theta: [1, 2, 3]}",
           "truth.theta: must have 36 entries, got 3"},
          {[](TruthSpec& t) { t.kind = "list"; }, "theta: must have 36 entries, got 0",
           "truth: {kind: list, theta: []}", "truth.theta: must have 36 entries, got 0"},
      });
}

TEST(OptionsCheck, Deployment) {
  using config::Deployment;
  ExpectCases<Deployment>(
      TwoHosts(), [](const Deployment& d) { return config::CheckDeployment(d, 2); },
      {
          {[](Deployment& d) { d.domain = 233; }, "domain: must be an integer in [0, 232], got 233",
           "deployment: {domain: 233, hosts: {}}",
           "deployment.domain: must be an integer in [0, 232], got 233"},
          {[](Deployment& d) { d.hosts[1].sensors = {0}; },
           "hosts: 'sensor 1' runs on no host (field_sim, actor and sensor 0..1 must each be on "
           "exactly one host)",
           "sensors: {n_s: 2}\ndeployment: {hosts: {a: {processes: [field_sim, actor, sensor 0]}}}",
           "deployment.hosts: 'sensor 1' runs on no host (field_sim, actor and sensor 0..1 must "
           "each be on exactly one host)"},
          {[](Deployment& d) { d.hosts[1].name = "a b"; },
           "hosts: host names must be 1-64 letters, digits, '_', '-' or '.', got 'a b'",
           "deployment: {hosts: {'a b': {processes: [field_sim]}}}",
           "deployment.hosts: host names must be 1-64 letters, digits, '_', '-' or '.', got 'a b'"},
          // A sensor the mission does not have, a process on two hosts: the loader refuses these
          // at their place in the YAML list, the check in the struct (which has no such place).
          {[](Deployment& d) {
             d.hosts[1].sensors = {0, 1, 2};
           },
           "hosts.b.processes: must be field_sim, actor or 'sensor K' with K in [0, 1], got "
           "'sensor 2'",
           "sensors: {n_s: 2}\ndeployment: {hosts: {a: {processes: [field_sim, actor, sensor 2]}}}",
           "deployment.hosts.a.processes[2]: must be field_sim, actor or 'sensor K' with K in [0, "
           "1], got 'sensor 2'"},
          {[](Deployment& d) { d.hosts[1].field_sim = true; },
           "hosts.b.processes: 'field_sim' is already on host a (every process runs on exactly one "
           "host)",
           "sensors: {n_s: 2}\ndeployment: {hosts: {a: {processes: [field_sim, actor, sensor 0]}, "
           "b: {processes: [sensor 1, field_sim]}}}",
           "deployment.hosts.b.processes[1]: 'field_sim' is already on host a (every process runs "
           "on exactly one host)"},
          {[](Deployment& d) {
             d.discovery = "server";
             d.servers = {{"z", "10.0.0.1", 11811}};
           },
           "server.host: must be one of the deployment hosts (a | b), got 'z'",
           std::string(kTwoHostsYaml) +
               "  discovery: server\n  server: {host: z, address: 10.0.0.1}\n",
           "deployment.server.host: must be one of the deployment hosts (a | b), got 'z'"},
          {[](Deployment& d) {
             d.discovery = "server";
             d.servers = {{"a", "10.0.0.256", 11811}};
           },
           "server.address: must be an IPv4 address such as 10.77.0.1, got '10.0.0.256'",
           std::string(kTwoHostsYaml) +
               "  discovery: server\n  server: {host: a, address: 10.0.0.256}\n",
           "deployment.server.address: must be an IPv4 address such as 10.77.0.1, got "
           "'10.0.0.256'"},
          {[](Deployment& d) {
             d.discovery = "server";
             d.servers = {{"a", "10.0.0.1", 0}};
           },
           "server.port: must be an integer in [1, 65535], got 0",
           std::string(kTwoHostsYaml) +
               "  discovery: server\n  server: {host: a, address: 10.0.0.1, port: 0}\n",
           "deployment.server.port: must be an integer in [1, 65535], got 0"},
      });
  // -1 is "not set" in the struct; written in YAML it is refused.
  Deployment unset = TwoHosts();
  unset.domain = -1;
  EXPECT_EQ(First(config::CheckDeployment(unset, 2)), "(none)");
  EXPECT_EQ(Refusal("deployment: {domain: -1, hosts: {}}"),
            "deployment.domain: must be an integer in [0, 232], got -1");
}

TEST(OptionsCheck, Security) {
  using config::Security;
  ExpectCases<Security>(
      Security{}, [](const Security& s) { return config::CheckSecurity(s); },
      {
          {[](Security& s) { s.enabled = true; },
           "dir: is required with enabled: true (the credentials directory tools/make_security "
           "makes)",
           "security: {enabled: true}",
           "security.dir: is required with security.enabled: true (the credentials directory "
           "tools/make_security makes)"},
          {[](Security& s) { s.dir = "creds "; },
           "dir: must be a path without control characters or spaces at either end",
           "security: {dir: \"creds \"}",
           "security.dir: must be a path without control characters or spaces at either end"},
      });
}

TEST(OptionsCheck, Faults) {
  using config::Faults;
  Faults valid;
  valid.present = true;
  valid.inject.resize(1);
  valid.inject[0].tick = 5;
  const std::string yaml = "kind: ipast\nsensors: {n_s: 2}\nfaults: ";
  ExpectCases<Faults>(
      valid, [](const Faults& f) { return config::CheckFaults(f, 2, 800); },
      {
          {[](Faults& f) { f.report_timeout = 0.0; }, "report_timeout: must be in (0, 3600], got 0",
           yaml + "{report_timeout: 0}", "faults.report_timeout: must be in (0, 3600], got 0"},
          {[](Faults& f) { f.actor_restarts = 101; },
           "actor_restarts: must be an integer in [0, 100], got 101",
           yaml + "{actor_restarts: 101}",
           "faults.actor_restarts: must be an integer in [0, 100], got 101"},
          {[](Faults& f) { f.sensor_restarts = -1; },
           "sensor_restarts: must be an integer in [0, 100], got -1",
           yaml + "{sensor_restarts: -1}",
           "faults.sensor_restarts: must be an integer in [0, 100], got -1"},
          {[](Faults& f) { f.inject[0].sensor_id = 2; },
           "inject[0].sensor: must be an integer in [0, 1], got 2",
           yaml + "{inject: [{sensor: 2, tick: 5}]}",
           "faults.inject[0].sensor: must be an integer in [0, 1], got 2"},
          {[](Faults& f) { f.inject[0].tick = 801; },
           "inject[0].tick: must be an integer in [1, 800], got 801",
           yaml + "{inject: [{sensor: 0, tick: 801}]}",
           "faults.inject[0].tick: must be an integer in [1, 800], got 801"},
          {[](Faults& f) { f.inject[0].kind = "stop"; },
           "inject[0].seconds: must be > 0 with kind: stop",
           yaml + "{inject: [{sensor: 0, tick: 5, kind: stop}]}",
           "faults.inject[0].seconds: must be > 0 with kind: stop"},
          {[](Faults& f) {
             f.inject[0].kind = "stop";
             f.inject[0].seconds = 3601.0;
           },
           "inject[0].seconds: must be in [0, 3600], got 3601",
           yaml + "{inject: [{sensor: 0, tick: 5, kind: stop, seconds: 3601}]}",
           "faults.inject[0].seconds: must be in [0, 3600], got 3601"},
          {[](Faults& f) {
             f.inject[0].process = "actor";
             f.inject[0].sensor_id = -1;
           },
           "inject[0].process: an actor kill needs a restart: actor_restarts must be at least the "
           "number of actor kills (1)",
           yaml + "{inject: [{process: actor, tick: 5}]}",
           "faults.inject[0].process: an actor kill needs a restart: faults.actor_restarts must be "
           "at least the number of actor kills (1)"},
          {[](Faults& f) { f.inject.resize(1001, f.inject[0]); },
           "inject: must have at most 1000 items",
           [&] {
             std::string y = yaml + "{inject: [";
             for (int i = 0; i < 1001; ++i)
               y += std::string(i ? ", " : "") + "{sensor: 0, tick: 5}";
             return y + "]}";
           }(),
           "faults.inject: must have at most 1000 items"},
      });
}

TEST(OptionsCheck, Scenario) {
  const config::Scenario def = config::DefaultScenario();
  EXPECT_EQ(First(config::CheckScenario(def)), "(none)");
  for (const char* f : {"ipas_illustrative.yaml", "ipas_parameter_rich.yaml", "ipast_doors.yaml",
                        "ipast_faults.yaml", "ipast_illustrative.yaml", "ipast_long_ns25.yaml",
                        "deploy/ipast_illustrative_3hosts.yaml"}) {
    const config::Scenario s = config::LoadScenario(std::string(IPAS_SOURCE_DIR) + "/configs/" + f);
    EXPECT_EQ(First(config::CheckScenario(s)), "(none)") << f;
  }
  ExpectCases<config::Scenario>(
      def, [](const config::Scenario& s) { return config::CheckScenario(s); },
      {
          {[](config::Scenario& s) { s.name = "../../etc"; },
           "name: must be 1 to 64 of A-Z a-z 0-9 _ - . (it names the run directory), not starting "
           "with '.'",
           "name: ../../etc",
           "name: must be 1 to 64 of A-Z a-z 0-9 _ - . (it names the run directory), not starting "
           "with '.'"},
          {[](config::Scenario& s) {
             s.lo = 1.0;
             s.hi = -1.0;
           },
           "workspace.hi: must be greater than workspace.lo (1), got -1",
           "workspace: {lo: 1, hi: -1}",
           "workspace.hi: must be greater than workspace.lo (1), got -1"},
          {[](config::Scenario& s) { s.n_r = 1; },
           "grid.n_r: must be an integer in [2, 1000], got 1", "grid: {n_r: 1}",
           "grid.n_r: must be an integer in [2, 1000], got 1"},
          {[](config::Scenario& s) { s.offset = -1.0; }, "field.offset: must be >= 0, got -1",
           "field: {offset: -1}", "field.offset: must be >= 0, got -1"},
          {[](config::Scenario& s) { s.start_col = 20; },
           "start[0]: must be an integer in [0, 19], got '20'", "start: [20, 0]",
           "start[0]: must be an integer in [0, 19], got '20'"},
          {[](config::Scenario& s) { s.goal_row = 25; },
           "goal[1]: must be an integer in [0, 19], got '25'", "goal: [3, 25]",
           "goal[1]: must be an integer in [0, 19], got '25'"},
          {[](config::Scenario& s) {
             s.goal_col = 0;
             s.goal_row = 0;
           },
           "goal: must differ from start", "goal: [0, 0]", "goal: must differ from start"},
          {[](config::Scenario& s) { s.ipast.network.mode = estimation::EstimationMode::kIcf; },
           "estimation.mode: must be centralized with kind: ipas (the network modes run with "
           "kind: ipast), got 'icf'",
           "estimation: {mode: icf}",
           "estimation.mode: must be centralized with kind: ipas (the network modes run with "
           "kind: ipast), got 'icf'"},
          {[](config::Scenario& s) { s.faults.present = true; },
           "faults: is only allowed with kind: ipast", "faults: {report_timeout: 1}",
           "faults: is only allowed with kind: ipast"},
      });
  // -1 is the last column or row in the struct; written in YAML it is refused.
  config::Scenario last = def;
  last.goal_col = -1;
  last.goal_row = 3;
  EXPECT_EQ(First(config::CheckScenario(last)), "(none)");
  EXPECT_EQ(Refusal("goal: [-1, 3]"), "goal[0]: must be an integer in [0, 19], got '-1'");

  // Every problem, by YAML path in section order; a check that needs a bad key is skipped.
  config::Scenario bad = def;
  bad.offset = -1.0;
  bad.basis.n_p = 10;
  bad.truth.kind = "list";  // and no theta: skipped while n_p is bad
  bad.ipas.n_s = 0;
  bad.ipas.gamma = 1.0;
  bad.security.enabled = true;
  std::vector<std::string> keys;
  for (const util::OptionProblem& p : config::CheckScenario(bad)) keys.push_back(p.key);
  EXPECT_EQ(keys, (std::vector<std::string>{"field.offset", "field.n_p", "sensors.n_s",
                                            "ipas.gamma", "security.dir"}));
  EXPECT_EQ(InvalidArgument([&] { config::RequireValid(bad); }),
            "field.offset: must be >= 0, got -1");

  // kind: ipast checks the IPAST options, the dynamics and the faults too.
  config::Scenario tv = config::ParseScenario("kind: ipast\n");
  EXPECT_EQ(First(config::CheckScenario(tv)), "(none)");
  tv.ipast.dt_m = 0.07;
  EXPECT_EQ(First(config::CheckScenario(tv)),
            "time.dt_m: must be a multiple of time.dt_kf (0.05), got 0.07");
  tv.ipast.dt_m = 0.1;
  tv.dynamics.q = 0.0;
  EXPECT_EQ(First(config::CheckScenario(tv)), "dynamics.q: must be > 0, got 0");
  tv.dynamics.q = 0.01;
  tv.faults.present = true;
  tv.faults.inject.resize(1);
  tv.faults.inject[0].tick = 0;
  EXPECT_EQ(First(config::CheckScenario(tv)),
            "faults.inject[0].tick: must be an integer in [1, 800], got 0");
}

}  // namespace
}  // namespace ipas
