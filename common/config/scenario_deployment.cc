// Where the mission's processes run (deployment: {discovery, domain, server, hosts}) and how
// they authenticate (security: {enabled, dir}). Read and written.
#include <algorithm>
#include <map>
#include <sstream>

#include "config/scenario_check.h"
#include "config/scenario_sections.h"

namespace ipas::config {

namespace {

// One entry of a host's process list into host; refused at its place in the list when it is no
// process of the mission or one already listed (where: process -> host).
void ParseProcess(const YAML::Node& entry, const std::string& at, int n_s, DeploymentHost* host,
                  std::map<std::string, std::string>* where) {
  const std::string bad = at + ": " + NotAProcess(n_s, Show(entry));
  if (!entry.IsScalar()) throw ConfigError(bad);
  const std::string v = entry.Scalar();
  std::string proc;
  if (v == "field_sim" || v == "actor") {
    proc = v;
    (v == "actor" ? host->actor : host->field_sim) = true;
  } else {
    std::istringstream is(v);
    std::string word, extra;
    long long id = -1;
    if (!(is >> word) || word != "sensor" || !(is >> id) || (is >> extra) || id < 0 || id >= n_s)
      throw ConfigError(bad);
    proc = ProcessName("sensor", static_cast<int>(id));
    host->sensors.push_back(static_cast<int>(id));
  }
  const auto it = where->find(proc);
  if (it != where->end()) throw ConfigError(at + ": " + AlreadyOnHost(proc, it->second));
  (*where)[proc] = host->name;
}

// hosts.NAME: {processes: [...]}, read from the raw node (host names are its keys).
DeploymentHost ParseHost(const std::string& name, const YAML::Node& h, const std::string& path,
                         int n_s, std::map<std::string, std::string>* where) {
  if (!h.IsMap())
    throw ConfigError(path + ": must be a mapping {processes: [...]}, got " + Show(h));
  for (const auto& hk : h) {
    const std::string k = hk.first.IsScalar() ? hk.first.Scalar() : "?";
    if (k != "processes")
      throw ConfigError(path + "." + k + ": unknown key (known here: processes)");
  }
  const YAML::Node procs = h["processes"];
  const std::string pp = path + ".processes";
  if (!procs) throw ConfigError(pp + ": is required (a list of field_sim, actor, sensor K)");
  if (!procs.IsSequence() || procs.size() == 0)
    throw ConfigError(pp + ": must be a non-empty list of field_sim, actor, sensor K, got " +
                      Show(procs));
  DeploymentHost host;
  host.name = name;
  for (std::size_t i = 0; i < procs.size(); ++i)
    ParseProcess(procs[i], pp + "[" + std::to_string(i) + "]", n_s, &host, where);
  std::sort(host.sensors.begin(), host.sensors.end());
  return host;
}

void ParseHosts(const YAML::Node& hosts, const std::string& path, int n_s, Deployment* d) {
  if (!hosts.IsMap() || hosts.size() == 0)
    throw ConfigError(path + ": must be a non-empty mapping host name -> {processes: [...]}, got " +
                      Show(hosts));
  std::map<std::string, std::string> where;  // process -> host
  for (const auto& kv : hosts) {
    // A name that is no text at all; CheckDeployment words the same refusal of a text.
    if (!kv.first.IsScalar()) throw ConfigError(path + ": " + BadHostName(Show(kv.first)));
    const std::string name = kv.first.Scalar();
    d->hosts.push_back(ParseHost(name, kv.second, path + "." + name, n_s, &where));
  }
}

// One server's {host, address, port}.
DeploymentServer ParseOneServer(Section& srv, const std::string& names) {
  DeploymentServer out;
  if (!srv.Has("host"))
    srv.Fail("host", "is required (the host that runs the server: " + names + ")");
  out.host = srv.Text("host", "");
  if (!srv.Has("address"))
    srv.Fail("address", "is required (the server host's IPv4 address the clients reach)");
  out.address = srv.Text("address", "");
  out.port = srv.Integer("port", out.port, DeploymentRanges::port);
  srv.Finish();
  return out;
}

// server: {host, address, port}, or a list of two such (a redundant pair); required with
// discovery: server and only allowed there.
void ParseServer(const YAML::Node& dep_node, Section& dep, Deployment& d) {
  const bool has_server = dep.Has("server");
  if (d.discovery != "server") {
    if (has_server) dep.Fail("server", "is only allowed with deployment.discovery: server");
    dep.Child("server");  // listed among the known keys
    return;
  }
  if (!has_server)
    dep.Fail("server", "is required with deployment.discovery: server ({host, address, port}, "
                       "or a list of two for a redundant pair)");
  std::string names;
  for (const DeploymentHost& h : d.hosts) names += (names.empty() ? "" : " | ") + h.name;
  if (dep_node["server"].IsSequence()) {
    std::vector<Section> list = dep.MapList("server", 2);
    if (list.empty()) dep.Fail("server", "must list one or two servers, got an empty list");
    for (Section& srv : list) d.servers.push_back(ParseOneServer(srv, names));
  } else {
    Section srv = dep.Child("server");
    d.servers.push_back(ParseOneServer(srv, names));
  }
}
}  // namespace

// Every process (field_sim, actor, sensor 0 .. N_S-1) must be on exactly one host.
void ParseDeployment(const YAML::Node& root_node, Section& root, Scenario& s) {
  const bool has = root.Has("deployment");
  Section dep = root.Child("deployment");  // listed among the known keys even when absent
  if (!has) return;
  Deployment& d = s.deployment;
  d.discovery = dep.Choice("discovery", d.discovery, {"multicast", "server"});
  d.domain = dep.Integer("domain", d.domain, DeploymentRanges::domain);
  // -1 is the struct's "not set"; a written domain is a domain id.
  if (dep.Has("domain") && d.domain == -1)
    dep.Fail("domain", util::OutOfRange(DeploymentRanges::domain, -1));
  RequireValidSoFar(s);  // the discovery and the domain (not present yet: no hosts to check)
  if (!dep.Has("hosts"))
    dep.Fail("hosts",
             "is required (a mapping: host name -> {processes: [field_sim, actor, "
             "sensor K, ...]})");
  dep.Child("hosts");  // marks the key as known
  ParseHosts(root_node["deployment"]["hosts"], dep.KeyPath("hosts"), s.ipas.n_s, &d);
  ParseServer(root_node["deployment"], dep, d);
  d.present = true;
  RequireValidSoFar(s);
  dep.Finish();
}

void EmitDeployment(YAML::Emitter& e, const Deployment& d) {
  if (!d.present) return;
  e << YAML::Key << "deployment" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "discovery" << YAML::Value << d.discovery;
  if (d.domain >= 0) e << YAML::Key << "domain" << YAML::Value << d.domain;
  if (d.discovery == "server") {
    auto one = [&](const DeploymentServer& srv) {
      e << YAML::Flow << YAML::BeginMap;
      e << YAML::Key << "host" << YAML::Value << srv.host;
      e << YAML::Key << "address" << YAML::Value << srv.address;
      e << YAML::Key << "port" << YAML::Value << srv.port;
      e << YAML::EndMap;
    };
    e << YAML::Key << "server" << YAML::Value;
    if (d.servers.size() == 1) {
      one(d.servers[0]);
    } else {
      e << YAML::BeginSeq;
      for (const DeploymentServer& srv : d.servers) one(srv);
      e << YAML::EndSeq;
    }
  }
  e << YAML::Key << "hosts" << YAML::Value << YAML::BeginMap;
  for (const DeploymentHost& h : d.hosts) {
    e << YAML::Key << h.name << YAML::Value << YAML::Flow << YAML::BeginMap;
    e << YAML::Key << "processes" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    if (h.field_sim) e << "field_sim";
    if (h.actor) e << "actor";
    for (int k : h.sensors) e << ProcessName("sensor", k);
    e << YAML::EndSeq << YAML::EndMap;
  }
  e << YAML::EndMap;
  e << YAML::EndMap;
}

const DeploymentHost* Deployment::Host(const std::string& name) const {
  for (const DeploymentHost& h : hosts)
    if (h.name == name) return &h;
  return nullptr;
}

// security: {enabled: BOOL, dir: PATH}; dir is required when enabled.
void ParseSecurity(Section& root, Scenario& s) {
  const bool has = root.Has("security");
  Section sec = root.Child("security");  // listed among the known keys even when absent
  if (!has) return;
  s.security.enabled = sec.Boolean("enabled", false);
  s.security.dir = sec.Text("dir", "");
  RequireValidSoFar(s);
  sec.Finish();
}

void EmitSecurity(YAML::Emitter& e, const Security& sec) {
  if (!sec.enabled && sec.dir.empty()) return;
  e << YAML::Key << "security" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "enabled" << YAML::Value << sec.enabled;
  if (!sec.dir.empty()) e << YAML::Key << "dir" << YAML::Value << sec.dir;
  e << YAML::EndMap;
}

std::string ProcessName(const std::string& kind, int id) {
  return kind == "sensor" ? "sensor " + std::to_string(id) : kind;
}

std::string NotAProcess(int n_s, const std::string& got) {
  const std::string sensors = n_s == 1 ? "0" : "[0, " + std::to_string(n_s - 1) + "]";
  return "must be field_sim, actor or 'sensor K' with K in " + sensors + ", got " + got;
}

std::string AlreadyOnHost(const std::string& process, const std::string& host) {
  return "'" + process + "' is already on host " + host +
         " (every process runs on exactly one host)";
}

std::string BadHostName(const std::string& got) {
  return "host names must be 1-64 letters, digits, '_', '-' or '.', got " + got;
}

}  // namespace ipas::config
