// What a scenario needs beyond the ranges of its keys: sizes that must fit each other (checked
// by CheckScenario, the same on every machine) and the memory and processes of a mission against
// what the machine it starts on has (CheckMachine; the `ipas` program applies it before it starts
// anything: `ipas validate`, `run`, `launch`, `compare`, `study ipast`). Each problem is named by
// the YAML path of the key that makes the mission too big, with the limit and the estimate.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "config/scenario.h"
#include "util/option_problem.h"

namespace ipas::config {

struct MissionLimits {
  // configs/qos/ipas_profiles.xml: max_instances 128 on every keyed topic (one instance per
  // sensor); a mission with more sensors loses samples beyond the 128th instance.
  static constexpr int max_sensors = 128;
  // The time-expanded planner numbers its (vertex, layer) states with 32-bit integers and refuses
  // a graph of 2^31 - 1 states or more (planning/time_expanded_setup.cc).
  static constexpr double max_planner_states = 2147483646.0;
};

// The structural sizes: sensors.n_s at most max_sensors; field.n_p at most N_G = n_r^2 (with
// more bases than grid vertices H^T H is singular and P_grid = (H^T R^-1 H)^-1 does not exist);
// kind ipast with a time-expanded actor planner (wait, nowait_expanded): N_G x layers of the
// first window within max_planner_states. Keys by YAML path; skipped for keys with a problem.
void CheckSizes(const Scenario& s, util::OptionProblems* out);

// Which of a mission's processes one machine runs (`ipas run` all, `ipas launch` one host's).
struct ProcessShare {
  bool field_sim = true;
  bool actor = true;
  int sensors = 0;
  bool in_process = false;        // --engine inproc: one process holds every node
  int discovery_servers = 0;      // fast-discovery-server processes that run here too
  int processes() const;
};
// Every process of the mission on this machine, in process or distributed.
ProcessShare WholeMission(const Scenario& s, bool in_process);

// `ipas run` of a scenario without a deployment section uses a redundant pair of private
// Discovery Servers from this many sensors on, multicast (simple discovery) below
// (docs/DEPLOYMENT.md: simple discovery costs every participant every other participant).
inline constexpr int kServerDiscoveryFromSensors = 16;
// How many discovery servers `ipas run` (everything on this machine) starts for s: the
// deployment's when it says discovery: server, 2 when it has no deployment and N_S >=
// kServerDiscoveryFromSensors, else 0.
int LocalDiscoveryServers(const Scenario& s);
// How many of the deployment's servers run on `host`.
int ServersOnHost(const Deployment& d, const std::string& host);

// The memory a mission's share needs at its peak, by its dominant allocations (bytes; only the
// big ones are counted). Measured against: a static mission of N_G 10^4, N_P 1600 (estimate
// within 3% of each process's peak), IPAST on 1600 vertices x 1601 layers (15% under).
struct MemoryPart {
  std::string what;  // "the field simulator's per-tick history of Theta (8 B x 10000 x 1000001)"
  std::string key;   // the YAML path it grows with most
  double bytes = 0.0;
};
struct MemoryEstimate {
  std::vector<MemoryPart> parts;  // largest first
  double total = 0.0;
};
MemoryEstimate EstimateMemory(const Scenario& s, const ProcessShare& share);

// What this machine allows: the memory available now (MemAvailable, and the cgroup's limit less
// its usage when lower) and the tasks (threads) this user may run (RLIMIT_NPROC).
struct Machine {
  double available_bytes = std::numeric_limits<double>::infinity();
  double max_tasks = std::numeric_limits<double>::infinity();
  static Machine Here();
};

// Threads a mission process runs (Fast DDS's own, the main thread): 9 measured, with a margin.
constexpr int kTasksPerProcess = 12;

// The share's memory estimate within the machine's available memory, its processes' tasks within
// its task limit.
util::OptionProblems CheckMachine(const Scenario& s, const ProcessShare& share, const Machine& m);
// Throws ConfigError("key: message") with CheckMachine's first problem on this machine.
void RequireRunnableHere(const Scenario& s, const ProcessShare& share);

// "10.4 TB", "1.5 GB", "820 MB", "12 kB": a byte count for messages.
std::string FormatBytes(double bytes);

}  // namespace ipas::config
