// A scenario: every parameter of a mission with its default (configs/ipas_illustrative.yaml
// lists them; docs/ALGORITHMS.md says where each comes from), loaded from YAML and validated
// before anything runs: an unknown key, a wrong type or an impossible value is refused with its
// YAML path and the allowed range. Pure: yaml-cpp in the .cc only.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "field/basis.h"
#include "field/dynamics.h"
#include "ipas/ipas.h"
#include "ipas/ipast.h"
#include "ipas/problem.h"

namespace ipas::config {

struct TruthSpec {
  std::string kind = "random";  // random | list
  double lo = 0.0;              // random: theta_n ~ U(lo, hi)
  double hi = 10.0;
  std::uint64_t seed = 11;
  std::vector<double> theta;    // list: N_P values, x-fastest from the lower-left basis
};

// Where the mission's processes run (docs/PROTOCOL.md, Deployment), optional. A process is named
// "field_sim", "actor" or "sensor K" (K in [0, N_S - 1]); every process is on exactly one host.
struct DeploymentHost {
  std::string name;
  bool field_sim = false;
  bool actor = false;
  std::vector<int> sensors;  // ascending
};

// A Fast DDS Discovery Server of the deployment: `fast-discovery-server -i ID` (ID its place in
// deployment.server) on `host`, listening on address:port (UDP).
struct DeploymentServer {
  std::string host;
  std::string address;
  int port = 11811;
};

struct Deployment {
  bool present = false;                 // the scenario has a deployment: section
  std::string discovery = "multicast";  // multicast (SPDP) | server (Fast DDS Discovery Server)
  int domain = -1;                      // DDS domain id; -1: not set (ipas launch uses 0)
  // discovery: server only: one server, or a redundant pair (ids 0 and 1, on different hosts
  // or ports); every participant is a client of each, so the mission outlives either one.
  std::vector<DeploymentServer> servers;
  std::vector<DeploymentHost> hosts;    // in file order

  // The host named `name`, or nullptr.
  const DeploymentHost* Host(const std::string& name) const;
};

// DDS-Security (docs/RELIABILITY.md), optional: security: {enabled: true, dir: DIR}. DIR holds the
// credentials tools/make_security makes (a test CA, an identity and a permissions document per
// role, the governance); `ipas run` makes them when DIR lacks them. A relative dir is resolved
// against the scenario file's directory by LoadScenario (ParseScenario keeps it as written).
struct Security {
  bool enabled = false;
  std::string dir;
};

// faults (kind: ipast; docs/PROTOCOL.md, Membership and Faults and restarts): the
// distributed actor's bound on waiting for a tick's reports before it marks the missing sensors
// lost, and faults injected at chosen ticks (tests, demos).
struct Faults {
  bool present = false;
  double report_timeout = 2.0;     // s (wall)
  std::vector<SensorFault> inject;  // kind kill | stop; process sensor | actor
  // How many times the launcher restarts an actor that died (by a signal), from its checkpoint
  // (actor_journal.h). > 0 makes the actor keep its journal (runs/<id>/checkpoint/). Lockstep.
  int actor_restarts = 0;
  // How many times the launcher restarts each sensor agent that died (by a signal), from its
  // checkpoint (mission/sensor_checkpoint.h, runs/<id>/checkpoint/sensor_<k>.json). Lockstep.
  int sensor_restarts = 0;
};

struct Scenario {
  std::string name = "ipas_default";
  std::string kind = "ipas";  // ipas (static, ch. 2) | ipast (time-varying, ch. 5)
  std::uint64_t seed = 1;  // measurement-noise seed
  double lo = -1.0, hi = 1.0;
  int n_r = 20;
  double offset = 1.0;
  field::BasisOptions basis;  // n_p, width, theta_guess; noise_std mirrors sensors.noise_std
  TruthSpec truth;
  int start_col = 0, start_row = 0;
  int goal_col = -1, goal_row = -1;  // -1: the last column/row
  IpasOptions ipas;                    // kind: ipas
  IpastOptions ipast;                  // kind: ipast (n_s, lambda_0 mirror the shared keys)
  field::DiffusionOptions dynamics;    // kind: ipast
  Deployment deployment;               // optional
  Security security;                   // optional; off by default
  Faults faults;                       // optional (kind: ipast)

  int StartVertex() const { return start_row * n_r + start_col; }
  int GoalVertex() const {
    return (goal_row < 0 ? n_r - 1 : goal_row) * n_r + (goal_col < 0 ? n_r - 1 : goal_col);
  }
};

// The built-in default: the illustrative example of Sec. 6.1.1 (N_G = 400, N_P = 36, N_S = 10).
Scenario DefaultScenario();

// Loads and validates; `source` names the file in messages. Throws ConfigError.
Scenario LoadScenario(const std::string& file);
Scenario ParseScenario(const std::string& yaml_text, const std::string& source = "<string>");

// The resolved scenario (every default filled in) as YAML that ParseScenario reads back.
std::string ScenarioToYaml(const Scenario& s);

// Throws ConfigError ("field: ...") when the bases have no P_grid on the grid (wide bases that
// are dependent in floating point; the loader already refuses more bases than grid points).
StaticProblem MakeProblem(const Scenario& s);
// (5.13)-(5.15) for kind: ipast: A^c from the basis, Q^c = q I, discretised at dt_kf.
field::DiscreteDynamics MakeDynamics(const Scenario& s, const StaticProblem& problem);
Eigen::VectorXd TruthTheta(const Scenario& s);

}  // namespace ipas::config
