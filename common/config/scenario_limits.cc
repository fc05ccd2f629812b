#include "config/scenario_limits.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "config/yaml_reader.h"
#include "ipas/ipast_options.h"

namespace ipas::config {

namespace {

constexpr double kDouble = 8.0;
// A mission process before it allocates anything of its own: the proportional set size (its
// share of the libraries, the DDS participant and its pools) of a process of the IPAST
// illustrative mission with 8 sensors was 10-11.5 MB; the `ipas` program running a small mission
// in process peaked at 17 MB resident.
constexpr double kProcessBytes = 12e6;
constexpr double kInProcessBytes = 17e6;
// The time-expanded planner per (vertex, layer) state: the threat layers the caller builds
// (8 B), the planner's layer-major copy (8 B), its search node (16 B) and its open list: 40 B
// reproduced the peaks measured on 1600 vertices x 1601 layers within 15%.
constexpr double kPlannerStateBytes = 40.0;

std::string Count(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, x < 1e7 ? "%.0f" : "%.3g", x);
  return buf;
}

struct Sizes {
  double n_g = 0, n_p = 0, n_s = 0;
  bool ipast = false;
  double ticks = 0, layers = 0;  // IPAST: the last tick; layers of the first planning window
  bool time_expanded = false;    // the actor plans on G x T
  bool networked = false;
  double degree = 0;             // a sensor's consensus neighbours at most
};

Sizes SizesOf(const Scenario& s) {
  Sizes z;
  z.n_g = static_cast<double>(s.n_r) * s.n_r;
  z.n_p = s.basis.n_p;
  z.n_s = s.ipas.n_s;
  z.ipast = s.kind == "ipast";
  if (!z.ipast) return z;
  const IpastTicks t = ToTicks(s.ipast);
  z.ticks = t.final_tick;
  z.layers = std::floor(static_cast<double>(t.final_tick) / t.s) + 1.0;
  z.time_expanded = s.ipast.waiting || !s.ipast.nowait_on_graph;
  z.networked = s.ipast.network.mode != estimation::EstimationMode::kCentralized;
  z.degree = s.ipast.network.graph == estimation::GraphKind::kRing ? std::min(2.0, z.n_s - 1)
                                                                    : z.n_s - 1;
  return z;
}

bool TicksKnown(const Scenario& s) {
  if (s.kind != "ipast") return true;
  try {
    ToTicks(s.ipast);
    return true;
  } catch (const std::invalid_argument&) {
    return false;
  }
}

void Add(MemoryEstimate* e, double copies, const std::string& what, const std::string& key,
         double bytes_each) {
  if (copies <= 0 || bytes_each <= 0) return;
  const std::string times = copies > 1 ? Count(copies) + " x " : "";
  e->parts.push_back({times + what, key, copies * bytes_each});
}

// What every process holding the mission's setup allocates at its peak: H, P_grid with the
// information matrix and the factorisation's temporaries (config/scenario.cc MakeProblem; 3 N_P^2
// measured in a sensor process of N_P = 1600), and for IPAST the dynamics (A, Q; with projection
// grid H and the Laplacian rows again).
void AddSetup(MemoryEstimate* e, const Scenario& s, const Sizes& z, double copies) {
  const bool grid_projection = z.ipast && s.dynamics.projection == field::DiffusionProjection::kGrid;
  const double h_copies = grid_projection ? 3 : 1;
  Add(e, copies, "the design matrix H (" + (grid_projection ? "3 x " : std::string()) +
                     "8 B x N_G " + Count(z.n_g) + " x N_P " + Count(z.n_p) + ")",
      "grid.n_r", h_copies * kDouble * z.n_g * z.n_p);
  const double mats = z.ipast ? 5 : 3;
  Add(e, copies, "P_grid, its factorisation" + std::string(z.ipast ? " and the dynamics" : "") +
                     " (" + Count(mats) + " x 8 B x N_P^2 " + Count(z.n_p * z.n_p) + ")",
      "field.n_p", mats * kDouble * z.n_p * z.n_p);
}

void AddIpastRoles(MemoryEstimate* e, const Sizes& z, const ProcessShare& share) {
  const double states = z.n_g * z.layers;
  const std::string window = "N_G " + Count(z.n_g) + " x " + Count(z.layers) + " layers";
  // The referee's optimum with waiting over the first window (ipas/ipast_result.cc) always
  // searches G x T; the actor's plans do with planner wait or nowait_expanded, else only their
  // threat layers are that big. One process plans on one thread: in process the search's
  // workspace is the referee's and the actor's in turn.
  const double searched = states <= MissionLimits::max_planner_states ? kPlannerStateBytes : kDouble;
  const double actor_plan = z.time_expanded ? searched : kDouble;
  if (share.field_sim) {
    Add(e, 1, "the field's history of Theta, one per tick (8 B x N_P " + Count(z.n_p) + " x " +
                  Count(z.ticks + 1) + " ticks)",
        "time.t_final", kDouble * z.n_p * (z.ticks + 1));
    Add(e, 1, "the referee's time-expanded plan (" + Count(searched) + " B x " + window + ")",
        "time.t_final", searched * states);
  }
  if (share.actor) {
    Add(e, 1, "the actor's filter (4 x 8 B x N_P^2 " + Count(z.n_p * z.n_p) + ")", "field.n_p",
        4 * kDouble * z.n_p * z.n_p);
    if (!(share.in_process && share.field_sim))
      Add(e, 1, "the actor's plan over the window (" + Count(actor_plan) + " B x " + window + ")",
          "time.t_final", actor_plan * states);
  }
  if (z.networked && share.sensors > 0) {
    // A node's filter, and one consensus message of N_P^2 from each neighbour in its inbox.
    Add(e, share.sensors, "a sensor's consensus filter and inbox ((4 + " + Count(z.degree) +
                              " neighbours) x 8 B x N_P^2 " + Count(z.n_p * z.n_p) + ")",
        "sensors.n_s", (4 + z.degree) * kDouble * z.n_p * z.n_p);
  }
}

std::string ReadWord(const std::string& file) {
  std::ifstream in(file);
  std::string w;
  in >> w;
  return w;
}

// The cgroup's memory limit less its usage (v2, else v1); infinity without one.
double CgroupRoom() {
  double limit = std::numeric_limits<double>::infinity(), used = 0.0;
  std::string max = ReadWord("/sys/fs/cgroup/memory.max");
  std::string cur = ReadWord("/sys/fs/cgroup/memory.current");
  if (max.empty()) {
    max = ReadWord("/sys/fs/cgroup/memory/memory.limit_in_bytes");
    cur = ReadWord("/sys/fs/cgroup/memory/memory.usage_in_bytes");
  }
  try {
    if (!max.empty() && max != "max") limit = std::stod(max);
    if (!cur.empty()) used = std::stod(cur);
  } catch (const std::exception&) {
    return std::numeric_limits<double>::infinity();
  }
  // v1 reports "no limit" as a number near 2^63.
  if (!(limit < 1e18)) return std::numeric_limits<double>::infinity();
  return std::max(0.0, limit - used);
}

double MemAvailable() {
  std::ifstream in("/proc/meminfo");
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string name;
    double kb = 0.0;
    if (ls >> name >> kb && name == "MemAvailable:") return kb * 1024.0;
  }
  const long pages = ::sysconf(_SC_AVPHYS_PAGES), size = ::sysconf(_SC_PAGESIZE);
  return pages > 0 && size > 0 ? static_cast<double>(pages) * size
                               : std::numeric_limits<double>::infinity();
}

}  // namespace

void CheckSizes(const Scenario& s, util::OptionProblems* out) {
  auto has = [&](const std::string& key) {
    return std::any_of(out->begin(), out->end(),
                       [&](const util::OptionProblem& p) { return p.key == key; });
  };
  const bool grid_ok = !has("grid.n_r"), n_p_ok = !has("field.n_p");
  const double n_g = static_cast<double>(s.n_r) * s.n_r;
  if (!has("sensors.n_s") && s.ipas.n_s > MissionLimits::max_sensors)
    out->push_back({"sensors.n_s", "must be at most " + std::to_string(MissionLimits::max_sensors) +
                                       " (the DDS QoS profiles hold one instance per sensor, "
                                       "128 at most), got " + std::to_string(s.ipas.n_s)});
  if (grid_ok && n_p_ok && s.basis.n_p > n_g)
    out->push_back({"field.n_p", "must be at most N_G = grid.n_r^2 (" + Count(n_g) +
                                     "): with more bases than grid vertices P_grid = (H^T R^-1 "
                                     "H)^-1 does not exist, got " + std::to_string(s.basis.n_p)});
  if (s.kind != "ipast" || !grid_ok || !TicksKnown(s)) return;
  const Sizes z = SizesOf(s);
  if (z.time_expanded && z.n_g * z.layers > MissionLimits::max_planner_states)
    out->push_back(
        {"time.t_final",
         std::string("with ipast.planner: ") + (s.ipast.waiting ? "wait" : "nowait_expanded") +
             " the time-expanded graph of the first window has N_G " + Count(z.n_g) + " x " +
             Count(z.layers) + " layers = " + Count(z.n_g * z.layers) +
             " states, more than the planner's " +
             std::to_string(static_cast<long long>(MissionLimits::max_planner_states)) +
             " (a shorter t_final, a longer time.dt_s, a coarser grid or planner: nowait)"});
}

int ProcessShare::processes() const {
  if (in_process) return 1;
  return (field_sim ? 1 : 0) + (actor ? 1 : 0) + sensors + discovery_servers;
}

int LocalDiscoveryServers(const Scenario& s) {
  if (s.deployment.present)
    return s.deployment.discovery == "server" ? static_cast<int>(s.deployment.servers.size()) : 0;
  return s.ipas.n_s >= kServerDiscoveryFromSensors ? 2 : 0;
}

int ServersOnHost(const Deployment& d, const std::string& host) {
  if (!d.present || d.discovery != "server") return 0;
  int n = 0;
  for (const DeploymentServer& srv : d.servers) n += srv.host == host ? 1 : 0;
  return n;
}

ProcessShare WholeMission(const Scenario& s, bool in_process) {
  ProcessShare p;
  p.sensors = s.ipas.n_s;
  p.in_process = in_process;
  p.discovery_servers = in_process ? 0 : LocalDiscoveryServers(s);
  return p;
}

MemoryEstimate EstimateMemory(const Scenario& s, const ProcessShare& share) {
  MemoryEstimate e;
  if (!TicksKnown(s)) return e;
  const Sizes z = SizesOf(s);
  const int mission_processes = (share.field_sim ? 1 : 0) + (share.actor ? 1 : 0) + share.sensors;
  AddSetup(&e, s, z, share.in_process ? 1 : mission_processes);
  if (z.ipast) {
    AddIpastRoles(&e, z, share);
  } else if (share.actor) {
    Add(&e, 1, "the actor's estimator (2 x 8 B x N_P^2 " + Count(z.n_p * z.n_p) + ")",
        "field.n_p", 2 * kDouble * z.n_p * z.n_p);
  }
  Add(&e, share.processes(), "a mission process's own (Fast DDS, libraries; measured)",
      "sensors.n_s", share.in_process ? kInProcessBytes : kProcessBytes);
  std::stable_sort(e.parts.begin(), e.parts.end(),
                   [](const MemoryPart& a, const MemoryPart& b) { return a.bytes > b.bytes; });
  for (const MemoryPart& p : e.parts) e.total += p.bytes;
  return e;
}

Machine Machine::Here() {
  Machine m;
  m.available_bytes = std::min(MemAvailable(), CgroupRoom());
  rlimit r{};
  if (::getrlimit(RLIMIT_NPROC, &r) == 0 && r.rlim_cur != RLIM_INFINITY)
    m.max_tasks = static_cast<double>(r.rlim_cur);
  return m;
}

util::OptionProblems CheckMachine(const Scenario& s, const ProcessShare& share, const Machine& m) {
  util::OptionProblems out;
  const MemoryEstimate e = EstimateMemory(s, share);
  if (!e.parts.empty() && e.total > m.available_bytes) {
    const MemoryPart& top = e.parts.front();
    out.push_back({top.key, "the mission needs about " + FormatBytes(e.total) + " of memory " +
                                (share.in_process ? "in process" : "in " +
                                     std::to_string(share.processes()) + " processes") +
                                ", more than the " + FormatBytes(m.available_bytes) +
                                " this machine has available; most of it: " + top.what + " = " +
                                FormatBytes(top.bytes)});
  }
  const double tasks = static_cast<double>(share.processes()) * kTasksPerProcess;
  if (!share.in_process && tasks > m.max_tasks)
    out.push_back({"sensors.n_s", "the mission's " + std::to_string(share.processes()) +
                                      " processes start about " + Count(tasks) +
                                      " threads, more than this user may run (RLIMIT_NPROC " +
                                      Count(m.max_tasks) + ")"});
  return out;
}

void RequireRunnableHere(const Scenario& s, const ProcessShare& share) {
  const util::OptionProblems p = CheckMachine(s, share, Machine::Here());
  if (!p.empty()) throw ConfigError(p.front().key + ": " + p.front().message);
}

std::string FormatBytes(double b) {
  char buf[32];
  if (b >= 1e12) {
    std::snprintf(buf, sizeof buf, "%.1f TB", b / 1e12);
  } else if (b >= 1e9) {
    std::snprintf(buf, sizeof buf, "%.1f GB", b / 1e9);
  } else if (b >= 1e6) {
    std::snprintf(buf, sizeof buf, "%.0f MB", b / 1e6);
  } else {
    std::snprintf(buf, sizeof buf, "%.0f kB", b / 1e3);
  }
  return buf;
}

}  // namespace ipas::config
